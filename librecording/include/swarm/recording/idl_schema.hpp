#pragma once
// The part of OMG IDL 4 that describes plain data, parsed at run time: modules, constants, enums,
// typedefs, structs of primitives, strings, bounded or unbounded sequences, arrays and other
// structs. This is how a recording's schemas (encoding "omgidl": the IDL text the types were
// generated from) are read back without a converter per type: `swarmctl echo` and `info --samples`
// decode any recorded sample with the schema stored next to it (cdr_json.hpp). Annotations are read
// and ignored (@final, @key, @appendable: a plain-CDR decode needs none of them); unions, bitsets,
// maps and inheritance are refused by name.

#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace swarm::recording::idl {

enum class Kind { boolean, char8, octet, int8, uint8, int16, uint16, int32, uint32, int64, uint64, float32, float64, string, sequence, enumeration, structure };

struct Struct;
struct Enum;

struct Type {
  Kind kind = Kind::int32;
  const Struct* structure = nullptr;    // Kind::structure
  const Enum* enumeration = nullptr;    // Kind::enumeration
  std::shared_ptr<const Type> element;  // Kind::sequence
  std::uint64_t bound = 0;              // sequence or string bound; 0: unbounded
  std::vector<std::uint64_t> dims;      // an array of this type (outermost first); empty: not an array
};

struct Member {
  std::string name;
  Type type;
};

struct Struct {
  std::string name;  // fully qualified, "swarm::msg::Vec2"
  std::vector<Member> members;
};

struct Enum {
  std::string name;
  std::vector<std::pair<std::string, std::int64_t>> values;  // in declaration order, with their values
  [[nodiscard]] const std::string* name_of(std::int64_t value) const;
};

// Not IDL this parser reads: names the line and what it found.
struct ParseError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Schema {
 public:
  // Throws ParseError.
  static Schema parse(std::string_view text);
  // A struct by its fully qualified name ("swarm::msg::PositionEstimates"; a leading "::" is allowed).
  [[nodiscard]] const Struct* find(std::string_view name) const;
  [[nodiscard]] std::vector<std::string> struct_names() const;

 private:
  friend class Parser;
  std::map<std::string, std::unique_ptr<Struct>, std::less<>> structs_;
  std::map<std::string, std::unique_ptr<Enum>, std::less<>> enums_;
  std::map<std::string, Type, std::less<>> typedefs_;
  std::map<std::string, std::int64_t, std::less<>> constants_;
};

}  // namespace swarm::recording::idl
