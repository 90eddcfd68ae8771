// The run-time IDL reader and the CDR-to-JSON decoder: swarm.idl parses whole; hand-made CDR in
// either byte order decodes to the fields, enums by name, doubles exact, NaN as null; bad bytes and
// unsupported IDL are refused with the field, the byte or the line.
#include "swarm/recording/cdr_json.hpp"
#include "swarm/recording/idl_schema.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

namespace swarm::recording {
namespace {

using idl::Schema;

std::string swarm_idl() {
  std::ifstream in(std::string(SWARM_SOURCE_DIR) + "/idl/dds/swarm.idl");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Plain CDR with its encapsulation header, aligned from the end of the header.
class Cdr {
 public:
  explicit Cdr(bool little) : little_(little) { bytes_ = {0x00, static_cast<std::uint8_t>(little ? 0x01 : 0x00), 0x00, 0x00}; }
  template <class T>
  Cdr& put(T v) {
    while ((bytes_.size() - 4) % sizeof(T)) bytes_.push_back(0);
    std::uint8_t b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (little_ != (std::endian::native == std::endian::little))
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    bytes_.insert(bytes_.end(), b, b + sizeof(T));
    return *this;
  }
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }

 private:
  bool little_;
  std::vector<std::uint8_t> bytes_;
};

TEST(IdlSchema, ParsesSwarmIdlWhole) {
  const Schema s = Schema::parse(swarm_idl());
  for (const char* t : {"swarm::msg::EmitterSchedule", "swarm::msg::EmitterAnnouncement", "swarm::msg::BearingMeasurement", "swarm::msg::PositionEstimates",
                        "swarm::msg::MotionCommands", "swarm::msg::ImuState", "swarm::msg::FormationStatus", "swarm::msg::GroundTruth"})
    EXPECT_NE(s.find(t), nullptr) << t;
  const auto* e = s.find("::swarm::msg::PositionEstimates");
  ASSERT_NE(e, nullptr);
  ASSERT_EQ(e->members[1].name, "estimates");
  EXPECT_EQ(e->members[1].type.kind, idl::Kind::sequence);
  EXPECT_EQ(e->members[1].type.bound, 1024u) << "MAX_DRONES";
  EXPECT_EQ(e->members[1].type.element->structure->name, "swarm::msg::PositionEstimate");
}

TEST(CdrJson, DecodesEitherByteOrderWithEnumsByNameAndNanAsNull) {
  const Schema s = Schema::parse(R"(
    module m {
      const unsigned long N = 3;
      enum Color { RED, GREEN, @value(7) BLUE };
      @final struct P { double x; double y; };
      typedef P Pair[2];
      @final struct S {
        @key long id;
        boolean on;
        long long stamp;
        Color c;
        sequence<P, N> ps;
        string name;
        Pair pair;
        octet o;
        float f;
      };
    };)");
  const auto* st = s.find("m::S");
  ASSERT_NE(st, nullptr);
  for (const bool little : {true, false}) {
    Cdr c(little);
    c.put<std::int32_t>(-5).put<std::uint8_t>(1).put<std::int64_t>(1'800'000'000'123'456'789).put<std::uint32_t>(7);
    c.put<std::uint32_t>(2).put<double>(0.1).put<double>(std::nan("")).put<double>(-3.5).put<double>(1e300);
    c.put<std::uint32_t>(4).put<char>('a').put<char>('b').put<char>('c').put<char>('\0');
    c.put<double>(1).put<double>(2).put<double>(3).put<double>(INFINITY);
    c.put<std::uint8_t>(200).put<float>(0.5f);
    const auto j = cdr_to_json(*st, c.bytes());
    EXPECT_EQ(j["id"], -5);
    EXPECT_EQ(j["on"], true);
    EXPECT_EQ(j["stamp"].get<std::int64_t>(), 1'800'000'000'123'456'789);
    EXPECT_EQ(j["c"], "BLUE");
    ASSERT_EQ(j["ps"].size(), 2u);
    EXPECT_EQ(j["ps"][0]["x"].get<double>(), 0.1);
    EXPECT_TRUE(j["ps"][0]["y"].is_null());
    EXPECT_EQ(j["ps"][1]["y"].get<double>(), 1e300);
    EXPECT_EQ(j["name"], "abc");
    ASSERT_EQ(j["pair"].size(), 2u);
    EXPECT_EQ(j["pair"][1]["x"].get<double>(), 3.0);
    EXPECT_TRUE(j["pair"][1]["y"].is_null());
    EXPECT_EQ(j["o"], 200);
    EXPECT_EQ(j["f"].get<double>(), 0.5);
    EXPECT_EQ(j.dump().find("\"id\":-5,\"on\":true,\"stamp\":1800000000123456789,\"c\":\"BLUE\""), 1u) << j.dump();
  }
}

TEST(CdrJson, BadBytesNameTheFieldAndTheByte) {
  const Schema s = Schema::parse("module m { enum E { A, B }; struct T { long a; sequence<long, 2> b; E e; }; };");
  const auto* t = s.find("m::T");
  auto error = [&](const std::vector<std::uint8_t>& bytes) {
    try {
      cdr_to_json(*t, bytes);
    } catch (const DecodeError& e) {
      return std::string(e.what());
    }
    return std::string("decoded");
  };
  EXPECT_NE(error({0, 1, 0}).find("encapsulation header"), std::string::npos);
  EXPECT_NE(error({0, 7, 0, 0, 1, 0, 0, 0}).find("0x0007"), std::string::npos) << "XCDR2 is named, not misread";
  EXPECT_NE(error({0, 1, 0, 0, 1, 0, 0}).find("a (byte 4)"), std::string::npos) << error({0, 1, 0, 0, 1, 0, 0});
  EXPECT_NE(error(Cdr(true).put<std::int32_t>(1).put<std::uint32_t>(3).bytes()).find("bound 2"), std::string::npos);
  EXPECT_NE(error(Cdr(true).put<std::int32_t>(1).put<std::uint32_t>(1).put<std::int32_t>(9).put<std::uint32_t>(5).bytes()).find("e (byte 16): 5 is not a value"),
            std::string::npos)
      << error(Cdr(true).put<std::int32_t>(1).put<std::uint32_t>(1).put<std::int32_t>(9).put<std::uint32_t>(5).bytes());
  EXPECT_EQ(error(Cdr(true).put<std::int32_t>(1).put<std::uint32_t>(1).put<std::int32_t>(9).put<std::uint32_t>(1).bytes()), "decoded");
  // An array longer than the bytes left is a bad length, not a long loop.
  const Schema big = Schema::parse("module m { struct T { octet a[1000000000]; }; };");
  try {
    cdr_to_json(*big.find("m::T"), std::vector<std::uint8_t>{0, 1, 0, 0, 1});
    ADD_FAILURE() << "decoded";
  } catch (const DecodeError& e) {
    EXPECT_NE(std::string(e.what()).find("1000000000 elements"), std::string::npos) << e.what();
  }
}

TEST(IdlSchema, RefusesWhatItDoesNotReadWithTheLine) {
  auto error = [](const char* text) {
    try {
      Schema::parse(text);
    } catch (const idl::ParseError& e) {
      return std::string(e.what());
    }
    return std::string("parsed");
  };
  EXPECT_NE(error("module m {\n union U switch (long) { case 1: long a; }; };").find("line 2: 'union' is not supported"), std::string::npos)
      << error("module m {\n union U switch (long) { case 1: long a; }; };");
  EXPECT_NE(error("struct S { Missing x; };").find("'Missing' is not a type declared before"), std::string::npos);
  EXPECT_NE(error("struct S { sequence<long, N> x; };").find("'N' is not a constant"), std::string::npos);
  EXPECT_NE(error("struct B { long a; }; struct S : B { long b; };").find("inheritance"), std::string::npos);
  EXPECT_NE(error("/* never closed").find("never ends"), std::string::npos);
  EXPECT_NE(error("module m { struct S { long a; };").find("expected '}'"), std::string::npos) << error("module m { struct S { long a; };");
  EXPECT_EQ(error("module a { struct P { long x; }; }; module b { struct Q { a::P p; sequence<sequence<long, 2>, 3> s; }; };"), "parsed");
  // A schema comes from a file: what would leave dangling members, overflow or exhaust the stack is refused.
  EXPECT_NE(error("struct A { long x; }; struct B { A a; }; struct A { B b; };").find("'A' is declared twice"), std::string::npos);
  EXPECT_NE(error("struct E { };").find("no members"), std::string::npos);
  EXPECT_NE(error("const long long N = 9223372036854775807 * 2;").find("out of range"), std::string::npos);
  EXPECT_NE(error((std::string("const long N = ") + std::string(200, '(') + "1" + std::string(200, ')') + ";").c_str()).find("nested deeper"),
            std::string::npos);
  std::string deep = "struct S { ";
  for (int k = 0; k < 100; ++k) deep += "sequence<";
  deep += "long";
  for (int k = 0; k < 100; ++k) deep += ">";
  deep += " s; };";
  EXPECT_NE(error(deep.c_str()).find("nested deeper"), std::string::npos);
}

}  // namespace
}  // namespace swarm::recording
