#include "recording_query.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace swarm::cli {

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
  auto at = [&](double s) { return first + static_cast<std::uint64_t>(std::llround(s * 1e9)); };
  if (range.start_s) q.start = at(*range.start_s);
  if (range.end_s) q.end = at(*range.end_s);
  if (q.end < q.start) throw std::invalid_argument(fmt::format("--end ({} s) is before --start ({} s)", *range.end_s, range.start_s.value_or(0.0)));
  return q;
}

}  // namespace swarm::cli
