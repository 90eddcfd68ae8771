#include "sample_json.hpp"

#include "swarm/msg/idl_text.hpp"
#include "swarm/recording/cdr_json.hpp"

#include <fmt/format.h>

namespace swarm::cli {

const recording::idl::Schema& build_schema() {
  static const recording::idl::Schema schema = recording::idl::Schema::parse(msg::idl_text());
  return schema;
}

nlohmann::ordered_json sample_json(const std::string& type_name, const std::vector<std::uint8_t>& cdr) {
  const auto* type = build_schema().find(type_name);
  if (!type) throw recording::DecodeError(fmt::format("swarm.idl defines no type {}", type_name));
  return recording::cdr_to_json(*type, cdr);
}

nlohmann::ordered_json RecordingJson::operator()(const recording::Message& m) {
  const auto* schema = m.schema;
  if (!schema) throw recording::DecodeError(fmt::format("channel {} has no schema", m.channel->topic));
  if (schema->encoding != "omgidl" || m.channel->message_encoding != "cdr")
    throw recording::DecodeError(fmt::format("channel {}: {} messages with a {} schema (this reader decodes cdr with omgidl)", m.channel->topic,
                                             m.channel->message_encoding, schema->encoding));
  auto& parsed = parsed_[schema];
  if (!parsed) {
    try {
      parsed = std::make_unique<recording::idl::Schema>(recording::idl::Schema::parse(schema->data));
    } catch (const recording::idl::ParseError& e) {
      throw recording::DecodeError(fmt::format("schema {} of channel {}: {}", schema->name, m.channel->topic, e.what()));
    }
  }
  const auto* type = parsed->find(schema->name);
  if (!type) throw recording::DecodeError(fmt::format("schema {} of channel {} does not define {}", schema->name, m.channel->topic, schema->name));
  return recording::cdr_to_json(*type, m.data);
}

}  // namespace swarm::cli
