// libFuzzer: arbitrary bytes as an MCAP file, read through its summary (or scanned), scanned, and
// every message decoded with every schema the file holds as IDL. Reading must end in a result or a
// FormatError/DecodeError, never a crash, and what the scan counts must be what it reads.
#include "swarm/recording/cdr_json.hpp"
#include "swarm/recording/idl_schema.hpp"
#include "swarm/recording/mcap_reader.hpp"
#include "swarm/recording/mcap_writer.hpp"

#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>

// SWARM_FUZZ_SEED_DIR: write valid recordings there first (the seed corpus; none is committed).
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* dir = std::getenv("SWARM_FUZZ_SEED_DIR");
  if (!dir) return 0;
  using swarm::recording::Compression;
  for (const auto c : {Compression::none, Compression::zstd, Compression::lz4}) {
    swarm::recording::McapWriter w(std::string(dir) + "/seed-" + std::to_string(static_cast<int>(c)) + ".mcap",
                                   swarm::recording::WriterOptions{.compression = c, .chunk_bytes = 64});
    const auto s = w.add_schema("m::P", "omgidl", "module m { enum E { A, B }; struct P { long id; double x; sequence<E, 4> e; string s; }; };");
    const auto ch = w.add_channel(s, "p", "cdr", {{"dds.domain", "7"}});
    w.add_attachment({1, 1, "scenario", "text/plain", "mission {}"});
    for (std::uint8_t k = 0; k < 6; ++k) {
      const std::vector<std::uint8_t> cdr{0, 1, 0, 0, k, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0xf0, 0x3f, 1, 0, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0, 'a', 0};
      w.write({ch, k, 1000u + k, 999u + k}, cdr);
    }
  }
  return 0;
}

namespace {

void read(const std::string& path, bool scan) {
  try {
    const swarm::recording::McapReader reader(path, scan);
    std::map<const swarm::recording::mcap::Schema*, std::unique_ptr<swarm::recording::idl::Schema>> parsed;
    std::uint64_t n = 0;
    (void)reader.attachments();
    (void)reader.metadata();
    reader.read({}, [&](const swarm::recording::Message& m) {
      ++n;
      if (!m.schema) return;
      auto& p = parsed[m.schema];
      try {
        if (!p) p = std::make_unique<swarm::recording::idl::Schema>(swarm::recording::idl::Schema::parse(m.schema->data));
        if (const auto* type = p->find(m.schema->name)) (void)swarm::recording::cdr_to_json(*type, m.data);
      } catch (const swarm::recording::idl::ParseError&) {
      } catch (const swarm::recording::DecodeError&) {
      }
    });
    // A scan counts exactly the messages it reads (a summary may claim anything).
    if (!reader.indexed() && n != reader.statistics().message_count) std::abort();
  } catch (const swarm::recording::mcap::FormatError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The reader takes a path: an in-memory file, seen through /proc.
  const int fd = ::memfd_create("mcap-fuzz", 0);
  if (fd < 0) std::abort();
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd, data + done, size - done);
    if (n <= 0) std::abort();
    done += static_cast<std::size_t>(n);
  }
  const std::string path = "/proc/self/fd/" + std::to_string(fd);
  read(path, false);
  read(path, true);
  ::close(fd);
  return 0;
}
