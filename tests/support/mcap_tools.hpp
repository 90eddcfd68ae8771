#pragma once
// Checks a recording with tools no one here wrote: tests/mcap/check_recording.mjs, which reads the
// file with @mcap/core (McapIndexedReader: magics, footer, summary and chunk CRCs; the data-section
// CRC it computes itself; or McapStreamReader for a file whose recorder was killed) and decodes every
// message with @lichtblick/omgidl-serialization from the schema inside the file, then compares the
// counts and every field with `swarmctl info --samples`. Node and the pinned npm packages come from
// `./run.sh test` (Debian's nodejs, `npm ci --prefix tests/mcap`).

#include "info_command.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace swarm::test {

inline std::string mcap_tools_dir() { return std::string(SWARM_SOURCE_DIR) + "/tests/mcap"; }

// Runs the checker; "" when it accepts the file, else why not (its output).
inline std::string run_mcap_checker(const std::string& args) {
  if (!std::filesystem::exists(mcap_tools_dir() + "/node_modules/@mcap/core"))
    return "the npm MCAP tools are not installed: npm ci --prefix tests/mcap (./run.sh test does)";
  const std::string out = std::filesystem::temp_directory_path() / fmt::format("swarm-mcap-check-{}.out", ::getpid());
  const int rc = std::system(fmt::format("node {}/check_recording.mjs {} > {} 2>&1", mcap_tools_dir(), args, out).c_str());
  std::ifstream in(out);
  std::stringstream text;
  text << in.rdbuf();
  std::filesystem::remove(out);
  return rc == 0 ? "" : fmt::format("check_recording.mjs {} (exit {}): {}", args, rc, text.str());
}

// An indexed recording: @mcap/core and Lichtblick's decoder agree with `swarmctl info --samples`.
inline void expect_tools_accept(const std::string& recording) {
  const std::string samples = recording + ".samples.jsonl";
  {
    std::ofstream out(samples);
    std::stringstream err;
    cli::InfoOptions o;
    o.path = recording;
    o.samples = true;
    ASSERT_EQ(cli::run_info(o, out, err), 0) << err.str();
  }
  EXPECT_EQ(run_mcap_checker(fmt::format("--file {} --samples {}", recording, samples)), "");
  std::filesystem::remove(samples);
}

// A recording whose recorder died: @mcap/core's stream reader takes its complete chunks (at least
// `min_messages` messages, each decoded from the file's schema) without an error.
inline void expect_stream_readable(const std::string& recording, long min_messages) {
  EXPECT_EQ(run_mcap_checker(fmt::format("--file {} --stream --min-messages {}", recording, min_messages)), "");
}

}  // namespace swarm::test
