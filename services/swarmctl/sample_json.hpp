#pragma once
// Samples as JSON, from the one description of their types (swarm.idl, read at run time by
// librecording's IDL reader, cdr_json.hpp), not from a converter per type: `swarmctl echo` on the
// bus, `echo --from` and `info --samples` on a recording (decoded with the schema stored in the
// file, so an older recording prints with the IDL it was recorded with), `status --json`.

#include "swarm/dds/raw_type.hpp"
#include "swarm/dds/topics.hpp"
#include "swarm/recording/idl_schema.hpp"
#include "swarm/recording/mcap_reader.hpp"

#include <nlohmann/json.hpp>

#include <map>
#include <memory>
#include <string>

namespace swarm::cli {

// The parsed swarm.idl this build was generated from.
const recording::idl::Schema& build_schema();

// A CDR sample of the type `type_name` (of build_schema()) as JSON. Throws recording::DecodeError.
nlohmann::ordered_json sample_json(const std::string& type_name, const std::vector<std::uint8_t>& cdr);

// A typed sample as JSON: serialised by its generated type support, then decoded as above.
template <class T>
nlohmann::ordered_json sample_json(const T& topic, const typename T::Type& sample) {
  return sample_json(dds::type_name(topic), dds::encode_cdr(topic, sample));
}

// Decodes a recording's messages with the schemas stored in it (each parsed once).
class RecordingJson {
 public:
  // Throws recording::DecodeError naming the channel when its schema is not omgidl, does not parse,
  // or does not define the schema's name; or when the message does not decode.
  nlohmann::ordered_json operator()(const recording::Message& m);

 private:
  std::map<const recording::mcap::Schema*, std::unique_ptr<recording::idl::Schema>> parsed_;
};

}  // namespace swarm::cli
