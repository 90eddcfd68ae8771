#include "recording_file.hpp"

#include "swarm/msg/idl_text.hpp"

#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#ifndef SWARM_BUILD
#define SWARM_BUILD "unknown"
#endif

namespace swarm::cli {
namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("cannot read scenario {}", path));
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

RecordingFile::RecordingFile(const std::string& path, const RecordingInfo& info, recording::WriterOptions options)
    : writer_(path, std::move(options)) {
  const std::uint64_t now = now_unix_ns();
  const std::string scenario_name = info.scenario_path.empty() ? "" : std::filesystem::path(info.scenario_path).filename().string();
  writer_.add_metadata({"silentswarm",
                        {{"recorder", info.recorder}, {"domain", std::to_string(info.domain)}, {"start_unix_ns", std::to_string(now)},
                         {"build", SWARM_BUILD}, {"scenario", scenario_name}}});
  if (!info.scenario_path.empty()) writer_.add_attachment({now, now, scenario_name, "text/x-protobuf-text", read_file(info.scenario_path)});
  std::map<std::string, std::uint16_t> schemas;  // one per type: sim/ground_truth and sim/emission share GroundTruth's
  dds::for_each_topic([&](const auto& t) {
    const std::string type = dds::type_name(t);
    auto& schema = schemas[type];
    if (schema == 0) schema = writer_.add_schema(type, "omgidl", std::string(msg::idl_text()));
    channels_[std::string(t.name)] = writer_.add_channel(schema, std::string(t.name), "cdr", channel_metadata(t, info.domain));
  });
  sequence_.assign(channels_.size() + 1, 0);
}

void RecordingFile::write(std::uint16_t channel, std::span<const std::uint8_t> cdr, std::uint64_t log_ns, std::uint64_t publish_ns) {
  writer_.write({channel, ++sequence_.at(channel), log_ns, publish_ns}, cdr);
}

}  // namespace swarm::cli
