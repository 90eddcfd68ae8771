#include "swarm/recording/cdr_json.hpp"

#include <fmt/format.h>

#include <bit>
#include <cmath>
#include <cstring>

namespace swarm::recording {
namespace {

using J = nlohmann::ordered_json;
using idl::Kind;

class CdrReader {
 public:
  CdrReader(std::span<const std::uint8_t> body, bool little) : in_(body), little_(little) {}

  J value(const idl::Type& t, std::string& path, std::size_t dim = 0) {
    // Every element takes at least a byte: more of them than bytes left is a bad length, and the
    // nesting is bounded, so that no input or schema runs the decoder out of stack.
    if (++depth_ > kMaxDepth) fail(path, fmt::format("nested deeper than {}", kMaxDepth), pos_);
    struct Leave {
      int& d;
      ~Leave() { --d; }
    } leave{depth_};
    if (dim < t.dims.size()) {
      if (t.dims[dim] > left()) fail(path, fmt::format("an array of {} elements, {} bytes left", t.dims[dim], left()), pos_);
      J a = J::array();
      for (std::uint64_t i = 0; i < t.dims[dim]; ++i) {
        const std::size_t mark = path.size();
        path += fmt::format("[{}]", i);
        a.push_back(value(t, path, dim + 1));
        path.resize(mark);
      }
      return a;
    }
    switch (t.kind) {
      case Kind::boolean: {
        const std::uint8_t b = raw<std::uint8_t>(path);
        if (b > 1) fail(path, fmt::format("boolean {} is neither 0 nor 1", b), last_);
        return J(b == 1);
      }
      case Kind::char8: return J(std::string(1, static_cast<char>(raw<std::uint8_t>(path))));
      case Kind::octet:
      case Kind::uint8: return J(raw<std::uint8_t>(path));
      case Kind::int8: return J(raw<std::int8_t>(path));
      case Kind::int16: return J(raw<std::int16_t>(path));
      case Kind::uint16: return J(raw<std::uint16_t>(path));
      case Kind::int32: return J(raw<std::int32_t>(path));
      case Kind::uint32: return J(raw<std::uint32_t>(path));
      case Kind::int64: return J(raw<std::int64_t>(path));
      case Kind::uint64: return J(raw<std::uint64_t>(path));
      case Kind::float32: return number(raw<float>(path));
      case Kind::float64: return number(raw<double>(path));
      case Kind::string: {
        const std::uint32_t n = raw<std::uint32_t>(path);  // with its terminating NUL
        if (n == 0) return J("");
        if (n > left()) fail(path, fmt::format("a string of {} bytes, {} left", n, left()), last_);
        if (t.bound && n - 1 > t.bound) fail(path, fmt::format("a string of {} characters, bound {}", n - 1, t.bound), last_);
        std::string s(reinterpret_cast<const char*>(in_.data() + pos_), n - 1);
        pos_ += n;
        return J(s);
      }
      case Kind::sequence: {
        const std::uint32_t n = raw<std::uint32_t>(path);
        if (t.bound && n > t.bound) fail(path, fmt::format("a sequence of {} elements, bound {}", n, t.bound), last_);
        if (n > left()) fail(path, fmt::format("a sequence of {} elements, {} bytes left", n, left()), last_);
        J a = J::array();
        for (std::uint32_t i = 0; i < n; ++i) {
          const std::size_t mark = path.size();
          path += fmt::format("[{}]", i);
          a.push_back(value(*t.element, path));
          path.resize(mark);
        }
        return a;
      }
      case Kind::enumeration: {
        const std::uint32_t v = raw<std::uint32_t>(path);
        const std::string* name = t.enumeration->name_of(v);
        if (!name) fail(path, fmt::format("{} is not a value of {}", v, t.enumeration->name), last_);
        return J(*name);
      }
      case Kind::structure: return structure(*t.structure, path);
    }
    return J(nullptr);
  }

  J structure(const idl::Struct& s, std::string& path) {
    J o = J::object();
    for (const auto& m : s.members) {
      const std::size_t mark = path.size();
      path += (path.empty() ? "" : ".") + m.name;
      o[m.name] = value(m.type, path);
      path.resize(mark);
    }
    return o;
  }

  [[nodiscard]] std::size_t left() const { return in_.size() - pos_; }

 private:
  static J number(double v) { return std::isfinite(v) ? J(v) : J(nullptr); }

  // `at`: the offset of the field in the body (the message's byte is 4 more: the header).
  [[noreturn]] static void fail(const std::string& path, const std::string& what, std::size_t at) {
    throw DecodeError(fmt::format("{} (byte {}): {}", path.empty() ? "sample" : path, at + 4, what));
  }

  template <class T>
  T raw(const std::string& path) {
    constexpr std::size_t n = sizeof(T);
    pos_ = (pos_ + n - 1) / n * n;  // aligned to its size from the end of the encapsulation header
    if (n > in_.size() || pos_ > in_.size() - n) fail(path, fmt::format("{} bytes needed, {} left", n, pos_ > in_.size() ? 0 : in_.size() - pos_), pos_);
    last_ = pos_;
    std::uint8_t b[n];
    std::memcpy(b, in_.data() + pos_, n);
    if (little_ != (std::endian::native == std::endian::little))
      for (std::size_t i = 0; i < n / 2; ++i) std::swap(b[i], b[n - 1 - i]);
    pos_ += n;
    T v;
    std::memcpy(&v, b, n);
    return v;
  }

  std::span<const std::uint8_t> in_;
  bool little_;
  std::size_t pos_ = 0;
  std::size_t last_ = 0;  // where the last primitive read began
  int depth_ = 0;
  static constexpr int kMaxDepth = 64;
};

}  // namespace

nlohmann::ordered_json cdr_to_json(const idl::Struct& type, std::span<const std::uint8_t> cdr) {
  if (cdr.size() < 4) throw DecodeError(fmt::format("{}: {} bytes, less than the 4-byte encapsulation header", type.name, cdr.size()));
  // The representation identifier, big endian: 0x0000 CDR_BE, 0x0001 CDR_LE (XCDR1 plain).
  const unsigned id = (cdr[0] << 8) | cdr[1];
  if (id != 0x0000 && id != 0x0001)
    throw DecodeError(fmt::format("{}: encapsulation 0x{:04x} is not plain CDR (0x0000 or 0x0001); only plain CDR is decoded", type.name, id));
  CdrReader r(cdr.subspan(4), id == 0x0001);
  std::string path;
  return r.structure(type, path);
}

}  // namespace swarm::recording
