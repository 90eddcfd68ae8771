// swarmctl record: every topic of a mission to an MCAP file.
#include "command.hpp"
#include "observe_command.hpp"

#include "swarm/dds/service_main.hpp"

#include <iostream>
#include <memory>

namespace swarm::cli {

std::vector<Command> add_record(CLI::App& app) {
  struct Options {
    ObserveOptions observe;
    std::string output, scenario;
    recording::Compression compression = recording::Compression::zstd;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("record", "Record every topic of a mission to an MCAP file (the samples as CDR, swarm.idl as their schema)");
  cmd->add_option("-o,--output", o->output, "The recording to write (created or replaced)")->required();
  cmd->add_option("--domain", o->observe.domain, "DDS domain (default: $SWARM_DOMAIN_ID, else 0)")->check(CLI::Range(0, 232));
  auto* duration =
      cmd->add_option("--duration", o->observe.wait_s, "Stop after this many seconds (default: until Ctrl-C)")->check(finite_range(0.0, 864000.0));
  cmd->add_option("--profile", o->observe.profile, "Fast DDS XML profile");
  dds::add_security_option(*cmd);
  add_compression_option(*cmd, o->compression);
  cmd->add_option("--scenario", o->scenario, "The mission's scenario file, kept in the recording for `swarmctl plot`")->check(CLI::ExistingFile);
  return {{cmd,
           [o, duration] {
             if (duration->count() == 0) o->observe.wait_s = 0;
             return run_record(o->output, o->scenario, o->compression, o->observe, std::cout, std::cerr);
           },
           true}};
}

}  // namespace swarm::cli
