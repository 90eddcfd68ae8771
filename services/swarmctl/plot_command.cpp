#include "plot_command.hpp"

#include "plot_svg.hpp"
#include "recording_mission.hpp"

#include <fmt/format.h>

#include <fstream>
#include <ostream>

namespace swarm::cli {

int run_plot(const PlotOptions& o, std::ostream& out, std::ostream& err) {
  RecordedMission rec;
  try {
    rec = recorded_mission(o.input, o.scenario, o.range);
  } catch (const RecordingError& e) {
    err << "swarmctl plot: " << e.what() << "\n";
    return e.corrupt ? 1 : 2;
  }
  if (!rec.warning.empty()) err << "swarmctl plot: warning: " << rec.warning << "\n";
  const std::string svg = render_mission_svg(rec.mission, rec.source);
  std::ofstream file(o.output, std::ios::binary | std::ios::trunc);
  if (!(file << svg) || !file.flush()) {
    err << fmt::format("swarmctl plot: cannot write {}\n", o.output);
    return 2;
  }
  out << fmt::format("plot of {} ({} rounds, {}) written to {}\n", o.input, rec.mission.rounds.size() - 1,
                     rec.mission.converged ? "converged" : "not converged", o.output);
  return 0;
}

}  // namespace swarm::cli
