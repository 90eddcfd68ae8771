// libFuzzer: one line of `swarmctl locate` input, through the whole answer (parse, validate, locate,
// answer). The answer must be one line of valid JSON whatever the bytes.
#include "locate_command.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  swarm::cli::LocateCommand command;
  const std::string answer = command.process_line(std::string_view(reinterpret_cast<const char*>(data), size));
  if (answer.empty()) return 0;  // a blank line
  if (answer.find('\n') != std::string::npos) std::abort();
  (void)nlohmann::json::parse(answer);  // throws (and the fuzzer reports it) if the answer is not JSON
  return 0;
}
