// .swarmrec files: what is written reads back exactly; a file cut anywhere reads up to its last whole
// record and says where; corrupt bytes give the offset of the bad record; other files are refused.
#include "swarm/recording/recording_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <vector>

namespace swarm::recording {
namespace {

namespace fs = std::filesystem;

class RecordingFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("swarm-recording-test-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // Three samples: an estimate with a NaN heading, a measurement, a status.
  static std::vector<Record> samples() {
    std::vector<Record> out(3);
    out[0].set_receive_ns(1000);
    out[0].set_topic("swarm/position_estimates");
    out[0].mutable_position_estimates()->set_round(2);
    auto* e = out[0].mutable_position_estimates()->add_estimates();
    e->set_drone(3);
    e->set_round(2);
    e->set_status(ESTIMATE_OK);
    e->mutable_position()->set_x(101.25);
    e->mutable_position()->set_y(-0.1);
    e->set_heading_rad(std::numeric_limits<double>::quiet_NaN());
    out[1].set_receive_ns(2000);
    out[1].set_topic("swarm/bearing_measurement");
    auto* m = out[1].mutable_bearing_measurement();
    m->set_receiver(5);
    m->set_round(2);
    for (int k = 0; k < 4; ++k) {
      auto* b = m->add_bearings();
      b->set_signal(static_cast<std::uint32_t>(k));
      b->set_rad(0.1 * k);
    }
    out[2].set_receive_ns(3000);
    out[2].set_topic("swarm/formation_status");
    auto* s = out[2].mutable_formation_status();
    s->set_round(2);
    s->set_phase(PHASE_CONVERGED);
    for (int d = 0; d < 10; ++d) s->add_drones()->set_drone(d);
    return out;
  }

  std::vector<std::uint64_t> write(const std::string& file) {
    Header h;
    h.set_domain(42);
    RecordingWriter w(file, h);
    std::vector<std::uint64_t> ends{w.bytes()};
    for (const Record& r : samples()) {
      w.append(r);
      ends.push_back(w.bytes());
    }
    EXPECT_EQ(w.records(), 3);
    return ends;  // byte offsets where the header and each record end
  }

  static std::vector<Record> read_all(RecordingReader& r) {
    std::vector<Record> out;
    Record rec;
    while (r.next(rec)) out.push_back(rec);
    return out;
  }

  fs::path dir_;
};

TEST_F(RecordingFile, WhatIsWrittenReadsBackExactly) {
  const std::string f = path("a.swarmrec");
  const auto ends = write(f);
  EXPECT_EQ(fs::file_size(f), ends.back()) << "every record is in the file when append returns";
  RecordingReader r(f);
  ASSERT_FALSE(r.error()) << *r.error();
  EXPECT_EQ(r.header().magic(), kMagic);
  EXPECT_EQ(r.header().version(), kVersion);
  EXPECT_EQ(r.header().domain(), 42);
  const auto got = read_all(r);
  EXPECT_FALSE(r.error());
  EXPECT_FALSE(r.truncated());
  ASSERT_EQ(got.size(), 3u);
  const auto want = samples();
  for (std::size_t k = 1; k < 3; ++k) EXPECT_EQ(got[k].SerializeAsString(), want[k].SerializeAsString());
  ASSERT_EQ(got[0].position_estimates().estimates_size(), 1);
  EXPECT_TRUE(std::isnan(got[0].position_estimates().estimates(0).heading_rad())) << "NaN survives";
  EXPECT_EQ(got[0].position_estimates().estimates(0).position().x(), 101.25);
  EXPECT_EQ(r.offset(), ends.back());
}

TEST_F(RecordingFile, ARecordingOfPerDroneEstimatesIsRefusedWithTheReason) {
  // Version 1 (no checksums, the simplest to write by hand): a length-prefixed header record.
  Record first;
  first.mutable_header()->set_magic(kMagic);
  first.mutable_header()->set_version(1);
  const std::string bytes = first.SerializeAsString();
  ASSERT_LT(bytes.size(), 128u);  // a one-byte varint length
  std::ofstream(path("old.swarmrec"), std::ios::binary) << static_cast<char>(bytes.size()) << bytes;
  RecordingReader r(path("old.swarmrec"));
  ASSERT_TRUE(r.error());
  EXPECT_NE(r.error()->find("recording version 1 holds estimates and commands one sample per drone"), std::string::npos) << *r.error();
}

TEST_F(RecordingFile, ACutFileReadsUpToItsLastWholeRecordWhereverItIsCut) {
  const std::string f = path("a.swarmrec");
  const auto ends = write(f);
  std::ifstream in(f, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Every cut after the header: inside a record (truncated) or exactly at a record boundary (clean).
  for (std::uint64_t cut = ends[0]; cut < bytes.size(); ++cut) {
    const std::string g = path("cut.swarmrec");
    std::ofstream(g, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(cut));
    RecordingReader r(g);
    ASSERT_FALSE(r.error()) << "cut at " << cut << ": " << *r.error();
    const auto got = read_all(r);
    std::size_t whole = 0;
    while (whole + 1 < ends.size() && ends[whole + 1] <= cut) ++whole;
    EXPECT_EQ(got.size(), whole) << "cut at " << cut;
    EXPECT_EQ(r.offset(), ends[whole]) << "cut at " << cut;
    EXPECT_EQ(r.truncated(), cut != ends[whole]) << "cut at " << cut;
    EXPECT_FALSE(r.error()) << "a cut is not corruption";
    if (r.truncated()) {
      EXPECT_NE(r.summary().find("cut off at byte " + std::to_string(cut)), std::string::npos) << r.summary();
    }
  }
}

TEST_F(RecordingFile, CorruptBytesNameTheOffsetOfTheBadRecord) {
  const std::string f = path("a.swarmrec");
  const auto ends = write(f);
  std::ifstream in(f, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // The second sample's length prefix claims far more than any record: a corrupt length.
  std::string bad = bytes;
  for (int k = 0; k < 5; ++k) bad[ends[2] + k] = static_cast<char>(0xff);
  std::ofstream(path("b.swarmrec"), std::ios::binary).write(bad.data(), static_cast<std::streamsize>(bad.size()));
  RecordingReader r(path("b.swarmrec"));
  ASSERT_FALSE(r.error());
  EXPECT_EQ(read_all(r).size(), 2u);
  ASSERT_TRUE(r.error());
  EXPECT_NE(r.error()->find("corrupt record at byte " + std::to_string(ends[2])), std::string::npos) << *r.error();
  // Garbage inside a record body (an invalid wire type) is corrupt too, at that record's offset.
  bad = bytes;
  const std::size_t body = ends[0] + 1;  // the first sample is shorter than 128 bytes: one prefix byte
  ASSERT_LT(ends[1] - ends[0], 128u);
  bad[body] = static_cast<char>(0x0f);  // field 1, wire type 7: does not exist
  std::ofstream(path("c.swarmrec"), std::ios::binary).write(bad.data(), static_cast<std::streamsize>(bad.size()));
  RecordingReader c(path("c.swarmrec"));
  EXPECT_EQ(read_all(c).size(), 0u);
  ASSERT_TRUE(c.error());
  EXPECT_NE(c.error()->find("corrupt record at byte " + std::to_string(ends[0])), std::string::npos) << *c.error();
}

// The checksums find every flipped byte (without them many flips pass `swarmctl info`): in the
// header (corrupt header, not "not a recording") or at the byte offset of the record it hit.
TEST_F(RecordingFile, EveryFlippedByteIsFoundAndPlaced) {
  const std::string f = path("a.swarmrec");
  const auto ends = write(f);
  std::ifstream in(f, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::uint32_t state = 12345;
  for (int trial = 0; trial < 100; ++trial) {
    state = state * 1664525u + 1013904223u;
    const std::size_t at = state % bytes.size();
    std::string bad = bytes;
    bad[at] = static_cast<char>(bad[at] ^ static_cast<char>(1 + (state >> 24) % 255));
    const std::string g = path("flip.swarmrec");
    std::ofstream(g, std::ios::binary).write(bad.data(), static_cast<std::streamsize>(bad.size()));
    RecordingReader r(g);
    read_all(r);
    ASSERT_TRUE(r.error() || r.truncated()) << "flip at byte " << at << " went unnoticed";
    if (at < ends[0]) {
      ASSERT_TRUE(r.error());
      EXPECT_EQ(r.error()->find("not a SilentSwarm recording"), std::string::npos) << "a damaged header is a damaged recording: " << *r.error();
      continue;
    }
    // A cut only where nothing whole follows (a flipped length in the last record).
    if (r.truncated()) {
      EXPECT_GE(at, ends[ends.size() - 2]) << "flip at " << at << " taken for a cut";
      continue;
    }
    std::size_t record = 0;
    while (ends[record + 1] <= at) ++record;
    EXPECT_NE(r.error()->find("at byte " + std::to_string(ends[record])), std::string::npos) << "flip at " << at << ": " << *r.error();
  }
}

TEST_F(RecordingFile, SalvageSkipsADamagedRecordAndReadsTheRest) {
  const std::string f = path("a.swarmrec");
  const auto ends = write(f);
  std::ifstream in(f, std::ios::binary);
  std::string bad((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  bad[ends[1] + 3] = static_cast<char>(bad[ends[1] + 3] ^ 0x5a);  // inside the second sample
  const std::string g = path("damaged.swarmrec");
  std::ofstream(g, std::ios::binary).write(bad.data(), static_cast<std::streamsize>(bad.size()));
  RecordingReader strict(g);
  EXPECT_EQ(read_all(strict).size(), 1u);
  EXPECT_TRUE(strict.error());
  RecordingReader r(g, true);
  const auto got = read_all(r);
  EXPECT_FALSE(r.error()) << *r.error();
  ASSERT_EQ(got.size(), 2u) << "the first and the third sample";
  EXPECT_EQ(got[0].receive_ns(), 1000);
  EXPECT_EQ(got[1].receive_ns(), 3000);
  ASSERT_EQ(r.damage().size(), 1u);
  EXPECT_EQ(r.damage()[0].offset, ends[1]);
  EXPECT_EQ(r.damage()[0].kind, "checksum_mismatch");
  EXPECT_EQ(r.damage()[0].skipped_bytes, ends[2] - ends[1]);
  EXPECT_NE(r.summary().find("salvaged past 1 damaged"), std::string::npos) << r.summary();
}

TEST_F(RecordingFile, ASecondHeaderIsNamedWhereItStarts) {
  const std::string f = path("a.swarmrec");
  Header h;
  RecordingWriter w(f, h);
  w.append(samples()[0]);
  const std::uint64_t second = w.bytes();
  Record again;
  again.mutable_header()->set_magic(kMagic);
  w.append(again);
  RecordingReader r(f);
  read_all(r);
  ASSERT_TRUE(r.error());
  EXPECT_NE(r.error()->find("corrupt record at byte " + std::to_string(second) + ": a second header"), std::string::npos) << *r.error();
}

TEST_F(RecordingFile, OtherFilesAreRefusedWithAReason) {
  RecordingReader missing(path("none.swarmrec"));
  ASSERT_TRUE(missing.error());
  EXPECT_NE(missing.error()->find("cannot open"), std::string::npos) << *missing.error();
  std::ofstream(path("empty.swarmrec")).flush();
  RecordingReader empty(path("empty.swarmrec"));
  ASSERT_TRUE(empty.error());
  EXPECT_NE(empty.error()->find("empty file"), std::string::npos);
  RecordingReader text(std::string(SWARM_SOURCE_DIR) + "/scenarios/cumcm-q1-3.textproto");
  ASSERT_TRUE(text.error());
  EXPECT_NE(text.error()->find("not a SilentSwarm recording"), std::string::npos) << *text.error();
  Record none;
  EXPECT_FALSE(text.next(none)) << "nothing is read after an error";
}

TEST_F(RecordingFile, AnUnwritablePathIsAClearError) {
  try {
    RecordingWriter w(path("no/such/dir/a.swarmrec"), Header{});
    FAIL() << "created a file in a missing folder";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot create recording"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace swarm::recording
