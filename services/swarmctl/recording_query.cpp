#include "recording_query.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace swarm::cli {

OpenRecording open_recording(const std::string& path, const RecordingRange& range) {
  OpenRecording r{std::make_unique<recording::McapReader>(path), {}};
  r.query = make_query(*r.reader, range);
  return r;
}

std::string recorded_topics(const recording::McapReader& reader) {
  std::string names;
  for (const auto& [id, c] : reader.channels()) names += (names.empty() ? "" : ", ") + c.topic;
  return names.empty() ? "none" : names;
}

recording::Query make_query(const recording::McapReader& reader, const RecordingRange& range) {
  recording::Query q;
  for (const auto& t : range.topics) {
    if (!reader.channel(t)) throw std::invalid_argument(fmt::format("{} has no topic '{}' (it holds: {})", reader.path(), t, recorded_topics(reader)));
    q.topics.push_back(t);
  }
  const std::uint64_t first = reader.statistics().message_start_time;
  // Saturated: the first message's time comes from the file.
  auto at = [&](double s) {
    const auto d = static_cast<std::uint64_t>(std::llround(s * 1e9));
    return d > std::numeric_limits<std::uint64_t>::max() - first ? std::numeric_limits<std::uint64_t>::max() : first + d;
  };
  if (range.start_s) q.start = at(*range.start_s);
  if (range.end_s) q.end = at(*range.end_s);
  if (q.end < q.start) throw std::invalid_argument(fmt::format("--end ({} s) is before --start ({} s)", *range.end_s, range.start_s.value_or(0.0)));
  return q;
}

}  // namespace swarm::cli
