#include "emissions_report.hpp"

#include "recorded_topics.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <map>
#include <memory>
#include <ostream>
#include <set>

namespace swarm::cli {

int run_emissions_report(const EmissionsReportOptions& o, std::ostream& out, std::ostream& err) {
  OpenRecording file;
  try {
    RecordingRange r = o.range;
    r.topics = {};
    file = open_recording(o.path, r);
  } catch (const std::exception& e) {
    err << "swarmctl emissions: " << e.what() << "\n";
    return 2;
  }
  const auto& reader = file.reader;
  recording::Query& query = file.query;
  query.topics = {std::string(dds::kEmitterSchedule.name), std::string(dds::kEmitterAnnouncement.name)};
  std::map<std::uint32_t, std::set<int>> scheduled, participants;  // by round (round 0, the muster, has neither)
  std::map<int, std::set<std::uint32_t>> emitted;                  // by drone: the rounds
  std::map<int, long> emissions;                                   // by drone
  std::set<std::pair<std::uint32_t, std::uint32_t>> signals;       // (round, signal): one emission each
  long anonymous = 0;
  try {
    reader->read(query, [&](const recording::Message& m) {
      if (const auto s = decode(dds::kEmitterSchedule, m)) {
        if (s->round() == 0) return;
        scheduled[s->round()].insert(s->emitters().begin(), s->emitters().end());
        for (const auto& p : s->participants()) participants[s->round()].insert(p.drone());
      } else if (const auto a = decode(dds::kEmitterAnnouncement, m)) {
        // An emitter's announcement is durable and may be re-sent to a late reader: one per signal.
        if (!signals.insert({a->round(), a->signal()}).second) return;
        if (a->emitter() < 0) {
          ++anonymous;
          return;
        }
        ++emissions[a->emitter()];
        emitted[a->emitter()].insert(a->round());
      }
    });
  } catch (const std::exception& e) {
    err << "swarmctl emissions: " << e.what() << "\n";
    return 1;
  }
  if (!reader->damage().empty()) {
    err << fmt::format("swarmctl emissions: {} at byte {}: {}\n", o.path, reader->damage()[0].offset, reader->damage()[0].what);
    return 1;
  }
  if (scheduled.empty()) {
    err << fmt::format("swarmctl emissions: {} holds no emitter schedule{}\n", o.path, o.range.start_s || o.range.end_s ? " in that range" : "");
    return 1;
  }
  long drone_rounds = 0, emitting_rounds = 0, total = anonymous;
  for (const auto& [round, ps] : participants) drone_rounds += static_cast<long>(ps.size());
  for (const auto& [drone, rounds] : emitted) emitting_rounds += static_cast<long>(rounds.size());
  for (const auto& [drone, n] : emissions) total += n;
  const double silent = drone_rounds > 0 ? 100.0 * static_cast<double>(drone_rounds - emitting_rounds) / static_cast<double>(drone_rounds) : 0.0;
  // Drones scheduled to emit whose announcement is not in the recording.
  std::map<std::uint32_t, std::vector<int>> missing;
  for (const auto& [round, es] : scheduled)
    for (int e : es)
      if (!emitted[e].count(round)) missing[round].push_back(e);
  if (o.json) {
    nlohmann::ordered_json drones = nlohmann::ordered_json::array();
    for (const auto& [drone, rounds] : emitted)
      if (!rounds.empty()) drones.push_back({{"drone", drone}, {"emissions", emissions[drone]}, {"rounds", rounds}});
    nlohmann::ordered_json miss = nlohmann::ordered_json::object();
    for (const auto& [round, es] : missing) miss[std::to_string(round)] = es;
    out << nlohmann::ordered_json{{"path", o.path},
                                  {"rounds", scheduled.size()},
                                  {"emissions", total},
                                  {"anonymous", anonymous},
                                  {"drone_rounds", drone_rounds},
                                  {"silent_percent", silent},
                                  {"drones", drones},
                                  {"scheduled_not_announced", miss}}
               .dump()
        << "\n";
    return 0;
  }
  out << fmt::format("{}: {} rounds, {} emissions ({} anonymous); {:.1f} % of {} drone-rounds silent\n", o.path, scheduled.size(), total, anonymous,
                     silent, drone_rounds);
  out << fmt::format("{:>6}  {:>9}  {}\n", "drone", "emissions", "rounds");
  for (const auto& [drone, rounds] : emitted)
    if (!rounds.empty()) out << fmt::format("{:>6}  {:>9}  {}\n", fmt::format("FY{:02d}", drone), emissions[drone], fmt::join(rounds, ","));
  for (const auto& [round, es] : missing)
    out << fmt::format("  round {}: scheduled to emit but no announcement recorded: {}\n", round, fmt::join(es, ","));
  return 0;
}

}  // namespace swarm::cli
