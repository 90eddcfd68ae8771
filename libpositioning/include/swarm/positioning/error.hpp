#pragma once
// Typed errors for bad input and unsolvable geometry. Every failure of libpositioning is one of
// these codes with a message that names the offending value; nothing throws, nothing returns NaN.

#include <string>
#include <string_view>
#include <utility>
#include <variant>

namespace swarm::positioning {

enum class ErrorCode {
  invalid_angle,          // NaN, inf, or outside the model's range
  invalid_input,          // structurally wrong request (both models, a pair with itself, bad sigma)
  unknown_emitter,        // a measurement names an emitter that has no believed position
  too_few_emitters,       // fewer emitters/measurements than a fix needs
  coincident_emitters,    // two emitters at (numerically) the same place
  degenerate_geometry,    // the fix is not observable (e.g. receiver on the circle through the emitters)
  no_convergence,         // maximum likelihood did not converge
  ambiguous_position,     // several positions fit the measurements and no prior decides between them
  ambiguous_assignment,   // several emitter-number assignments fit the anonymous signals
};

std::string_view to_string(ErrorCode code);

struct Error {
  ErrorCode code;
  std::string message;
};

// A value or an Error. std::expected is C++23; this is the small subset we need.
template <class T>
class Result {
 public:
  Result(T value) : v_(std::move(value)) {}          // NOLINT(google-explicit-constructor)
  Result(Error error) : v_(std::move(error)) {}      // NOLINT(google-explicit-constructor)

  [[nodiscard]] bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }

  const T& value() const& { return std::get<0>(v_); }
  T& value() & { return std::get<0>(v_); }
  T&& value() && { return std::get<0>(std::move(v_)); }
  const T& operator*() const& { return value(); }
  const T* operator->() const { return &value(); }

  const Error& error() const { return std::get<1>(v_); }

 private:
  std::variant<T, Error> v_;
};

inline Error make_error(ErrorCode code, std::string message) { return Error{code, std::move(message)}; }

}  // namespace swarm::positioning
