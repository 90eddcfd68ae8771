#include "replay_sensor.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <stdexcept>

namespace swarm::drone {
namespace {

std::uint32_t signal_id(const nlohmann::json& v, const char* key) {
  if (!v.contains(key) || !v[key].is_number_unsigned() || v[key].get<std::uint64_t>() > 0xffffffffULL)
    throw std::invalid_argument(fmt::format("\"{}\" must be an unsigned 32-bit signal id", key));
  return v[key].get<std::uint32_t>();
}

double angle(const nlohmann::json& v, double lo, double hi, const char* what) {
  if (!v.contains("rad") || !v["rad"].is_number()) throw std::invalid_argument(fmt::format("{} needs a number \"rad\"", what));
  const double r = v["rad"].get<double>();
  if (!(r > lo && r < hi)) throw std::invalid_argument(fmt::format("{} rad = {} is outside ({}, {})", what, r, lo, hi));
  return r;
}

}  // namespace

ReplayBearingSource ReplayBearingSource::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open the bearing log", path));
  return parse(in, path);
}

ReplayBearingSource ReplayBearingSource::parse(std::istream& in, const std::string& name) {
  ReplayBearingSource out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    try {
      const nlohmann::json j = nlohmann::json::parse(line);
      if (!j.is_object()) throw std::invalid_argument("a record must be a JSON object");
      if (!j.contains("round") || !j["round"].is_number_unsigned() || j["round"].get<std::uint64_t>() < 1 || j["round"].get<std::uint64_t>() > 100000000)
        throw std::invalid_argument("\"round\" must be an integer >= 1");
      const int round = j["round"].get<int>();
      if (out.rounds_.count(round)) throw std::invalid_argument(fmt::format("round {} appears twice", round));
      const bool b = j.contains("bearings"), a = j.contains("angles");
      if (b == a) throw std::invalid_argument("give exactly one of \"bearings\" and \"angles\"");
      control::ReceiverMeasurement m;
      if (b) {
        if (!j["bearings"].is_array()) throw std::invalid_argument("\"bearings\" must be an array");
        for (const auto& e : j["bearings"]) {
          if (!e.is_object()) throw std::invalid_argument("a bearing must be an object");
          m.bearings.push_back({static_cast<int>(signal_id(e, "signal")), angle(e, -2 * M_PI, 2 * M_PI, "a bearing")});
        }
      } else {
        if (!j["angles"].is_array()) throw std::invalid_argument("\"angles\" must be an array");
        for (const auto& e : j["angles"]) {
          if (!e.is_object()) throw std::invalid_argument("an angle must be an object");
          m.angles.push_back({static_cast<int>(signal_id(e, "signal_a")), static_cast<int>(signal_id(e, "signal_b")), angle(e, 0.0, M_PI, "a pair angle")});
        }
      }
      if (j.contains("sigma_rad")) {
        if (!j["sigma_rad"].is_number() || !(j["sigma_rad"].get<double>() >= 0.0)) throw std::invalid_argument("\"sigma_rad\" must be a number >= 0");
        out.sigma_rad_ = j["sigma_rad"].get<double>();
      }
      out.rounds_[round] = std::move(m);
    } catch (const nlohmann::json::exception& e) {
      throw std::runtime_error(fmt::format("{}:{}: not JSON ({})", name, n, e.what()));
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(fmt::format("{}:{}: {}", name, n, e.what()));
    }
  }
  return out;
}

std::vector<std::uint32_t> ReplayBearingSource::heard(int round) const {
  std::vector<std::uint32_t> out;
  const auto it = rounds_.find(round);
  if (it == rounds_.end()) return out;
  for (const auto& b : it->second.bearings) out.push_back(static_cast<std::uint32_t>(std::get<int>(b.emitter)));
  for (const auto& a : it->second.angles)
    for (const auto* ref : {&a.a, &a.b}) {
      const auto s = static_cast<std::uint32_t>(std::get<int>(*ref));
      if (std::find(out.begin(), out.end(), s) == out.end()) out.push_back(s);
    }
  return out;
}

control::ReceiverMeasurement ReplayBearingSource::measure(int round) {
  const auto it = rounds_.find(round);
  return it == rounds_.end() ? control::ReceiverMeasurement{} : it->second;
}

}  // namespace swarm::drone
