#pragma once
// `swarmctl info FILE.swarmrec`: what a recording holds (its header, samples per topic, the time it
// spans, how the file ends), or with --samples every record as a JSON line
// {"receive_ns", "topic", "sample"} for jq and scripts. Reads the file only; no DDS.

#include "swarm/recording/recording.pb.h"

#include <nlohmann/json.hpp>

#include <iosfwd>
#include <string>

namespace swarm::cli {

// A record's sample as the JSON that `swarmctl echo` prints for the same sample on the bus.
nlohmann::ordered_json record_sample_json(const recording::Record& record);

// 0 read to the end (also a cut-off tail, reported), 1 corrupt record (named by byte offset),
// 2 not a readable recording.
// `salvage`: skip damaged records to the next good one (listed; exit 1 when any was skipped).
int run_info(const std::string& path, bool samples, bool json, bool salvage, std::ostream& out, std::ostream& err);

}  // namespace swarm::cli
