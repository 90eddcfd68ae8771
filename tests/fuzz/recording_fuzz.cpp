// libFuzzer: arbitrary bytes as a .swarmrec file, read strictly and salvaging. Every record read
// must parse; reading must end (error, cut or end of file) without a crash.
#include "swarm/recording/recording_file.hpp"

#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

// SWARM_FUZZ_SEED_DIR: write a valid recording there first (the seed corpus; none is committed).
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* dir = std::getenv("SWARM_FUZZ_SEED_DIR");
  if (!dir) return 0;
  swarm::recording::Header header;
  header.set_domain(7);
  swarm::recording::RecordingWriter writer(std::string(dir) + "/seed.swarmrec", header);
  for (int k = 0; k < 4; ++k) {
    swarm::recording::Record r;
    r.set_receive_ns(1000 * (k + 1));
    r.set_topic("swarm/position_estimates");
    auto* e = r.mutable_position_estimates()->add_estimates();
    e->set_drone(k);
    e->set_round(1);
    e->mutable_position()->set_x(10.0 * k);
    writer.append(r);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The reader takes a path: an in-memory file, seen through /proc.
  const int fd = ::memfd_create("swarmrec-fuzz", 0);
  if (fd < 0) std::abort();
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd, data + done, size - done);
    if (n <= 0) std::abort();
    done += static_cast<std::size_t>(n);
  }
  const std::string path = "/proc/self/fd/" + std::to_string(fd);
  for (const bool salvage : {false, true}) {
    swarm::recording::RecordingReader reader(path, salvage);
    swarm::recording::Record record;
    long n = 0;
    while (reader.next(record)) {
      if (record.has_header()) std::abort();  // a second header is never handed out as a sample
      ++n;
    }
    if (n != reader.records()) std::abort();
    (void)reader.summary();
  }
  ::close(fd);
  return 0;
}
