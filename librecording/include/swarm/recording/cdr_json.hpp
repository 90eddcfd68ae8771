#pragma once
// A CDR-encoded sample as JSON, decoded with its IDL (idl_schema.hpp), not with a converter per type:
// field names as in the IDL, nested structs as objects, sequences and arrays as arrays, enums by
// their enumerator names, 64-bit integers exact, doubles as the shortest text that reads back to the
// same double, NaN and infinities as null (JSON has neither).
//
// The encodings read are plain CDR (XCDR version 1) in either byte order, what Fast DDS 2.9 writes
// for @final types: a 4-byte encapsulation header, then the fields, each aligned to its size (at
// most 8) from the end of the header. Anything else is refused by name.

#include "swarm/recording/idl_schema.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <span>
#include <stdexcept>

namespace swarm::recording {

// What did not decode and where: the field's path and the byte offset.
struct DecodeError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Throws DecodeError (bytes too short, an unknown encapsulation, a sequence longer than its bound or
// than the bytes left, an enum value the IDL does not name).
nlohmann::ordered_json cdr_to_json(const idl::Struct& type, std::span<const std::uint8_t> cdr);

}  // namespace swarm::recording
