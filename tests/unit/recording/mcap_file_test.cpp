// MCAP files as librecording writes and reads them: records read back exactly, every CRC is filled
// and checked, a query reads only the chunks it needs, a file cut by a killed writer is scanned up
// to its last complete chunk and salvaged into an indexed one, damage is named by its byte offset.
#include "swarm/recording/mcap_reader.hpp"
#include "swarm/recording/mcap_writer.hpp"
#include "swarm/recording/salvage.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

namespace swarm::recording {
namespace {

namespace fs = std::filesystem;
constexpr std::uint64_t kT0 = 1'800'000'000'000'000'000;

std::vector<std::uint8_t> payload(int k, std::size_t n = 40) {
  std::vector<std::uint8_t> p(n);
  for (std::size_t i = 0; i < n; ++i) p[i] = static_cast<std::uint8_t>((k * 31 + static_cast<int>(i)) & 0xFF);
  return p;
}

class McapFile : public ::testing::TestWithParam<Compression> {
 protected:
  void SetUp() override { file_ = (fs::temp_directory_path() / ("swarm-mcap-test-" + std::to_string(::getpid()) + ".mcap")).string(); }
  void TearDown() override {
    fs::remove(file_);
    fs::remove(file_ + ".salvage");
    fs::remove(file_ + ".live");
  }

  // `n` messages alternating between two channels, 1 ms apart, in chunks of about `chunk` bytes.
  void write(int n, std::size_t chunk = 1024, bool close = true) {
    // A killed writer's file: a copy of what it had written when it died.
    McapWriter w(close ? file_ : file_ + ".live", WriterOptions{.compression = GetParam(), .chunk_bytes = chunk});
    const auto s = w.add_schema("test::A", "omgidl", "module test { struct A { long x; }; };");
    a_ = w.add_channel(s, "a", "cdr", {{"k", "v"}});
    b_ = w.add_channel(s, "b", "cdr", {});
    w.add_attachment({kT0, kT0, "scenario.textproto", "text/plain", "mission {}"});
    w.add_metadata({"silentswarm", {{"domain", "7"}}});
    for (int k = 0; k < n; ++k) {
      const auto p = payload(k);
      w.write({k % 2 ? b_ : a_, static_cast<std::uint32_t>(k / 2 + 1), kT0 + static_cast<std::uint64_t>(k) * 1'000'000, kT0 + static_cast<std::uint64_t>(k)}, p);
    }
    if (close) w.close();
    else {
      w.flush();
      fs::copy_file(file_ + ".live", file_, fs::copy_options::overwrite_existing);
      // ... the completed chunks, then half a chunk.
      std::string partial;
      mcap::Encoder(partial).chunk({kT0, kT0, 100, 0, ""}, std::string(100, 'x'));
      std::ofstream(file_, std::ios::binary | std::ios::app) << partial.substr(0, partial.size() / 2);
      cut_ = true;
    }
  }

  std::vector<Message> read_all(const McapReader& r, const Query& q = {}) {
    std::vector<Message> out;
    r.read(q, [&](const Message& m) {
      out.push_back(m);
      copies_.emplace_back(m.data.begin(), m.data.end());
    });
    for (std::size_t i = 0; i < out.size(); ++i) out[i].data = copies_[copies_.size() - out.size() + i];
    return out;
  }

  std::string file_;
  std::uint16_t a_ = 0, b_ = 0;
  bool cut_ = false;
  std::vector<std::vector<std::uint8_t>> copies_;
};

TEST_P(McapFile, MessagesReadBackExactlyThroughTheSummary) {
  write(200);
  const McapReader r(file_);
  ASSERT_TRUE(r.indexed()) << r.scan_reason();
  EXPECT_EQ(r.header().library, "silentswarm");
  EXPECT_EQ(r.statistics().message_count, 200u);
  EXPECT_EQ(r.statistics().channel_message_counts.at(a_), 100u);
  EXPECT_EQ(r.statistics().channel_count, 2u);
  EXPECT_EQ(r.statistics().schema_count, 1u);
  EXPECT_GT(r.chunk_indexes().size(), 3u) << "1 KiB chunks";
  EXPECT_EQ(r.statistics().chunk_count, r.chunk_indexes().size());
  EXPECT_EQ(r.statistics().message_start_time, kT0);
  EXPECT_EQ(r.statistics().message_end_time, kT0 + 199'000'000);
  ASSERT_EQ(r.channels().at(a_).metadata.at("k"), "v");
  EXPECT_EQ(r.data_section_crc_ok(), std::optional<bool>(true));
  const auto all = read_all(r);
  ASSERT_EQ(all.size(), 200u);
  for (int k = 0; k < 200; ++k) {
    EXPECT_EQ(all[k].header.log_time, kT0 + static_cast<std::uint64_t>(k) * 1'000'000);
    EXPECT_EQ(all[k].header.publish_time, kT0 + static_cast<std::uint64_t>(k));
    EXPECT_EQ(all[k].channel->topic, k % 2 ? "b" : "a");
    EXPECT_EQ(all[k].schema->name, "test::A");
    const auto want = payload(k);
    EXPECT_TRUE(std::equal(all[k].data.begin(), all[k].data.end(), want.begin(), want.end())) << "message " << k;
  }
  const auto att = r.attachments();
  ASSERT_EQ(att.size(), 1u);
  EXPECT_EQ(att[0].data, "mission {}");
  ASSERT_EQ(r.metadata().size(), 1u);
  EXPECT_EQ(r.metadata()[0].metadata.at("domain"), "7");
}

TEST_P(McapFile, AQueryByTopicAndTimeReadsOnlyWhatItAsksFor) {
  write(200);
  const McapReader r(file_);
  const auto some = read_all(r, Query{.topics = {"b"}, .start = kT0 + 50'000'000, .end = kT0 + 59'000'000});
  ASSERT_EQ(some.size(), 5u);  // b: odd k in [50, 59]
  for (const auto& m : some) EXPECT_EQ(m.channel->topic, "b");
  EXPECT_EQ(some.front().header.log_time, kT0 + 51'000'000);
  EXPECT_EQ(some.back().header.log_time, kT0 + 59'000'000);
  // A range outside the file reads nothing (and no chunk: a damaged one would throw).
  EXPECT_TRUE(read_all(r, Query{.start = kT0 + 10'000'000'000}).empty());
}

TEST_P(McapFile, AKilledWritersFileIsScannedToItsLastCompleteChunkAndSalvaged) {
  write(200, 1024, /*close=*/false);
  {
    const McapReader r(file_);
    EXPECT_FALSE(r.indexed());
    EXPECT_NE(r.scan_reason().find("no footer"), std::string::npos) << r.scan_reason();
    ASSERT_TRUE(r.cut_at().has_value());
    EXPECT_TRUE(r.damage().empty());
    EXPECT_EQ(read_all(r).size(), 200u) << "every message was in a completed chunk";
  }
  const SalvageReport rep = salvage(file_, GetParam());
  EXPECT_FALSE(rep.was_indexed);
  EXPECT_EQ(rep.messages, 200u);
  ASSERT_TRUE(rep.cut_at.has_value());
  const McapReader again(file_);
  ASSERT_TRUE(again.indexed()) << again.scan_reason();
  EXPECT_EQ(again.statistics().message_count, 200u);
  EXPECT_EQ(again.attachments().size(), 1u);
  EXPECT_EQ(again.metadata().size(), 1u);
  const auto all = read_all(again);
  ASSERT_EQ(all.size(), 200u);
  EXPECT_EQ(all[7].header.sequence, 4u);
  EXPECT_EQ(all[7].header.publish_time, kT0 + 7);
}

TEST_P(McapFile, ADamagedChunkIsNamedByItsOffsetAndSalvageDropsOnlyIt) {
  write(200);
  std::uint64_t chunk_at = 0;
  {
    const McapReader r(file_);
    chunk_at = r.chunk_indexes()[1].chunk_start_offset;
  }
  {
    std::fstream f(file_, std::ios::binary | std::ios::in | std::ios::out);
    f.seekp(static_cast<std::streamoff>(chunk_at + 80));  // inside its records
    f.put('\x5a');
  }
  const McapReader r(file_);
  EXPECT_TRUE(r.indexed()) << "the summary itself is intact";
  try {
    read_all(r);
    ADD_FAILURE() << "a damaged chunk was read";
  } catch (const mcap::FormatError& e) {
    EXPECT_EQ(e.offset, chunk_at);
    EXPECT_NE(std::string(e.what()).find("byte " + std::to_string(chunk_at)), std::string::npos) << e.what();
  }
  const SalvageReport rep = salvage(file_, GetParam());
  ASSERT_GE(rep.damage.size(), 1u);
  EXPECT_EQ(rep.damage[0].offset, chunk_at);
  EXPECT_GT(rep.messages, 150u);
  EXPECT_LT(rep.messages, 200u);
  const McapReader again(file_);
  EXPECT_TRUE(again.indexed());
  EXPECT_EQ(read_all(again).size(), rep.messages);
}

INSTANTIATE_TEST_SUITE_P(Compressions, McapFile, ::testing::Values(Compression::none, Compression::zstd, Compression::lz4),
                         [](const auto& p) { return std::string(p.param == Compression::none ? "none" : compression_name(p.param)); });

TEST(McapCrc, IsTheIeeeCrc32) { EXPECT_EQ(mcap::crc32(std::string_view("123456789")), 0xCBF43926u); }

TEST(McapFiles, ThatAreNotMcapAreRefusedByName) {
  const std::string f = (fs::temp_directory_path() / ("swarm-not-mcap-" + std::to_string(::getpid()))).string();
  for (const std::string& bytes : {std::string(""), std::string("round,error\n1,0.5\n"), std::string("\x0b\x0asilentswarm-recording\x10\x03", 25)}) {
    std::ofstream(f, std::ios::binary) << bytes;
    try {
      McapReader r(f);
      ADD_FAILURE() << "accepted " << bytes.size() << " bytes";
    } catch (const mcap::FormatError& e) {
      const std::string what = e.what();
      if (bytes.find("silentswarm-recording") != std::string::npos) {
        EXPECT_NE(what.find(".swarmrec"), std::string::npos) << what;
      } else {
        EXPECT_NE(what.find("not an MCAP file"), std::string::npos) << what;
      }
    }
  }
  fs::remove(f);
  EXPECT_THROW(McapReader("/nonexistent/x.mcap"), mcap::FormatError);
}

}  // namespace
}  // namespace swarm::recording

namespace swarm::recording {
namespace {

// The summary's SummaryOffset records (which neither our reader nor @mcap/core reads) point at the
// groups of one opcode each, exactly.
TEST(McapSummary, SummaryOffsetsPointAtEachGroupOfRecords) {
  const std::string file = (fs::temp_directory_path() / ("swarm-mcap-offsets-" + std::to_string(::getpid()) + ".mcap")).string();
  {
    McapWriter w(file, WriterOptions{.chunk_bytes = 256});
    const auto s = w.add_schema("t::A", "omgidl", "module t { struct A { long x; }; };");
    const auto c = w.add_channel(s, "a", "cdr", {});
    w.add_attachment({1, 1, "x", "text/plain", "y"});
    w.add_metadata({"m", {{"k", "v"}}});
    for (std::uint32_t k = 0; k < 50; ++k) w.write({c, k + 1, 1000u + k, 1000u + k}, payload(static_cast<int>(k)));
  }
  std::ifstream in(file, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto span = std::span(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  const std::size_t footer_at = bytes.size() - mcap::kMagic.size() - mcap::kFooterRecord;
  mcap::RecordView r;
  ASSERT_EQ(mcap::next_record(span, footer_at, 0, r), mcap::NextRecord::ok);
  const mcap::Footer f = mcap::Decoder(r.content, 0).footer();
  ASSERT_GT(f.summary_offset_start, f.summary_start);
  std::set<std::uint8_t> groups;
  for (std::uint64_t pos = f.summary_offset_start; pos < footer_at; pos = r.end()) {
    ASSERT_EQ(mcap::next_record(span, pos, 0, r), mcap::NextRecord::ok);
    ASSERT_EQ(r.op, static_cast<std::uint8_t>(mcap::Op::summary_offset));
    const mcap::SummaryOffset so = mcap::Decoder(r.content, 0).summary_offset();
    groups.insert(so.group_opcode);
    // The group: only records of its opcode, from its start to exactly its end.
    mcap::RecordView g;
    std::uint64_t at = so.group_start, n = 0;
    while (at < so.group_start + so.group_length) {
      ASSERT_EQ(mcap::next_record(span, at, 0, g), mcap::NextRecord::ok);
      EXPECT_EQ(g.op, so.group_opcode) << "at byte " << at;
      at = g.end();
      ++n;
    }
    EXPECT_EQ(at, so.group_start + so.group_length);
    EXPECT_GT(n, 0u);
  }
  const std::set<std::uint8_t> want{0x03, 0x04, 0x0B, 0x08, 0x0A, 0x0D};  // schema, channel, statistics, chunk, attachment and metadata indexes
  EXPECT_EQ(groups, want);
  fs::remove(file);
}

TEST(McapReaderBounds, AChunkClaimingGigabytesIsRefusedBeforeAnythingIsAllocated) {
  EXPECT_THROW(decompress(Compression::zstd, std::span<const std::uint8_t>(), 64ull << 30), std::runtime_error);
  const std::string small = compress(Compression::zstd, std::string(100, 'a'));
  const auto in = std::span(reinterpret_cast<const std::uint8_t*>(small.data()), small.size());
  EXPECT_THROW(decompress(Compression::zstd, in, 1u << 29), std::runtime_error) << "the frame says 100 bytes";
  EXPECT_EQ(decompress(Compression::zstd, in, 100), std::string(100, 'a'));
  // A chunk that does not shrink is stored as it is.
  const std::string file = (fs::temp_directory_path() / ("swarm-mcap-raw-" + std::to_string(::getpid()) + ".mcap")).string();
  {
    McapWriter w(file);
    const auto c = w.add_channel(w.add_schema("t::A", "omgidl", "module t { struct A { long x; }; };"), "a", "cdr", {});
    std::vector<std::uint8_t> noise(4096);
    std::uint64_t x = 88172645463325252ull;
    for (auto& b : noise) b = static_cast<std::uint8_t>((x ^= x << 13, x ^= x >> 7, x ^= x << 17) & 0xFF);
    w.write({c, 1, 1, 1}, noise);
  }
  const McapReader r(file);
  ASSERT_EQ(r.chunk_indexes().size(), 1u);
  EXPECT_EQ(r.chunk_indexes()[0].compression, "") << "random bytes do not compress";
  fs::remove(file);
}

}  // namespace
}  // namespace swarm::recording
