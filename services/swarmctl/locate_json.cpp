#include "locate_json.hpp"

#include <fmt/format.h>

namespace swarm::cli {
namespace {

using nlohmann::json;
using positioning::Error;
using positioning::ErrorCode;
using positioning::make_error;

// Field readers return an error naming the JSON path when the value has the wrong type.
std::optional<Error> read_number(const json& j, const char* key, const std::string& path, double& out,
                                 ErrorCode code = ErrorCode::invalid_input) {
  const auto it = j.find(key);
  if (it == j.end()) return make_error(code, fmt::format("{}.{} is missing", path, key));
  if (!it->is_number()) return make_error(code, fmt::format("{}.{} must be a number, got {}", path, key, it->dump()));
  out = it->get<double>();
  return std::nullopt;
}

std::optional<Error> read_id(const json& v, const std::string& path, int& out) {
  if (!v.is_number_integer())
    return make_error(ErrorCode::invalid_input, fmt::format("{} must be an integer emitter number, got {}", path, v.dump()));
  const auto id = v.get<long long>();
  if (id < 0 || id > 1'000'000)
    return make_error(ErrorCode::invalid_input, fmt::format("{} = {} is not a valid emitter number", path, id));
  out = static_cast<int>(id);
  return std::nullopt;
}

// An emitter reference: a number (known emitter) or a string (anonymous signal such as "s1").
std::optional<Error> read_ref(const json& j, const char* key, const std::string& path, positioning::SourceRef& out) {
  const auto it = j.find(key);
  if (it == j.end()) return make_error(ErrorCode::invalid_input, fmt::format("{}.{} is missing", path, key));
  if (it->is_string()) {
    out = it->get<std::string>();
    return std::nullopt;
  }
  int id = 0;
  if (auto e = read_id(*it, fmt::format("{}.{}", path, key), id)) return e;
  out = id;
  return std::nullopt;
}

std::optional<Error> read_emitters(const json& j, const char* key, std::vector<positioning::Emitter>& out) {
  const auto it = j.find(key);
  if (it == j.end()) return std::nullopt;
  if (!it->is_array()) return make_error(ErrorCode::invalid_input, fmt::format("{} must be an array", key));
  for (std::size_t i = 0; i < it->size(); ++i) {
    const json& e = (*it)[i];
    const std::string path = fmt::format("{}[{}]", key, i);
    if (!e.is_object()) return make_error(ErrorCode::invalid_input, fmt::format("{} must be an object", path));
    positioning::Emitter emitter;
    if (!e.contains("id")) return make_error(ErrorCode::invalid_input, fmt::format("{}.id is missing", path));
    if (auto err = read_id(e["id"], path + ".id", emitter.id)) return err;
    if (auto err = read_number(e, "x", path, emitter.position.x())) return err;
    if (auto err = read_number(e, "y", path, emitter.position.y())) return err;
    out.push_back(emitter);
  }
  return std::nullopt;
}

const json* array_field(const json& j, const char* key, std::optional<Error>& error) {
  const auto it = j.find(key);
  if (it == j.end()) return nullptr;
  if (!it->is_array()) error = make_error(ErrorCode::invalid_input, fmt::format("{} must be an array", key));
  return &*it;
}

std::optional<Error> read_options(const json& j, positioning::LocateOptions& options) {
  const auto it = j.find("options");
  if (it == j.end()) return std::nullopt;
  if (!it->is_object()) return make_error(ErrorCode::invalid_input, "options must be an object");
  if (const auto m = it->find("method"); m != it->end()) {
    if (*m == "closed_form") options.refine = false;
    else if (*m == "ml") options.refine = true;
    else return make_error(ErrorCode::invalid_input, fmt::format("options.method must be \"closed_form\" or \"ml\", got {}", m->dump()));
  }
  if (const auto c = it->find("closed_form"); c != it->end()) {
    if (*c == "inversion") options.closed_form = positioning::ClosedFormKind::inversion;
    else if (*c == "inscribed_circles") options.closed_form = positioning::ClosedFormKind::inscribed_circles;
    else
      return make_error(ErrorCode::invalid_input,
                        fmt::format("options.closed_form must be \"inversion\" or \"inscribed_circles\", got {}", c->dump()));
  }
  if (const auto k = it->find("max_iterations"); k != it->end()) {
    if (!k->is_number_integer() || k->get<long long>() < 0 || k->get<long long>() > 10000)
      return make_error(ErrorCode::invalid_input, "options.max_iterations must be an integer in [0, 10000]");
    options.max_iterations = k->get<int>();
  }
  return std::nullopt;
}

nlohmann::ordered_json assignment_json(const positioning::Assignment& a) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  for (const auto& [signal, id] : a) out[signal] = id;
  return out;
}

}  // namespace

positioning::Result<positioning::LocateRequest> parse_locate_request(const json& j) {
  if (!j.is_object()) return make_error(ErrorCode::invalid_input, fmt::format("a request must be a JSON object, got {}", j.type_name()));
  positioning::LocateRequest request;
  if (auto e = read_emitters(j, "emitters", request.emitters)) return *e;
  if (auto e = read_emitters(j, "candidates", request.candidates)) return *e;

  std::optional<Error> error;
  if (const json* angles = array_field(j, "angles", error)) {
    if (error) return *error;
    for (std::size_t i = 0; i < angles->size(); ++i) {
      const json& m = (*angles)[i];
      const std::string path = fmt::format("angles[{}]", i);
      if (!m.is_object()) return make_error(ErrorCode::invalid_input, path + " must be an object");
      positioning::PairAngle angle;
      if (auto e = read_ref(m, "a", path, angle.a)) return *e;
      if (auto e = read_ref(m, "b", path, angle.b)) return *e;
      if (auto e = read_number(m, "rad", path, angle.rad, ErrorCode::invalid_angle)) return *e;
      request.angles.push_back(angle);
    }
  }
  if (const json* bearings = array_field(j, "bearings", error)) {
    if (error) return *error;
    for (std::size_t i = 0; i < bearings->size(); ++i) {
      const json& m = (*bearings)[i];
      const std::string path = fmt::format("bearings[{}]", i);
      if (!m.is_object()) return make_error(ErrorCode::invalid_input, path + " must be an object");
      positioning::Bearing bearing;
      if (auto e = read_ref(m, "emitter", path, bearing.emitter)) return *e;
      if (auto e = read_number(m, "rad", path, bearing.rad, ErrorCode::invalid_angle)) return *e;
      request.bearings.push_back(bearing);
    }
  }
  if (const auto it = j.find("prior"); it != j.end()) {
    if (!it->is_object()) return make_error(ErrorCode::invalid_input, "prior must be an object {\"x\":..,\"y\":..}");
    positioning::Prior prior;
    if (auto e = read_number(*it, "x", "prior", prior.position.x())) return *e;
    if (auto e = read_number(*it, "y", "prior", prior.position.y())) return *e;
    if (it->contains("radius_m"))
      if (auto e = read_number(*it, "radius_m", "prior", prior.radius_m)) return *e;
    request.prior = prior;
  }
  if (const auto it = j.find("sigma_rad"); it != j.end()) {
    if (!it->is_number()) return make_error(ErrorCode::invalid_input, fmt::format("sigma_rad must be a number, got {}", it->dump()));
    request.sigma_rad = it->get<double>();
  }
  if (auto e = read_options(j, request.options)) return *e;
  return request;
}

nlohmann::ordered_json fix_to_json(const json& id, const positioning::Fix& fix) {
  nlohmann::ordered_json out;
  if (!id.is_null()) out["id"] = id;
  out["ok"] = true;
  out["x"] = fix.position.x();
  out["y"] = fix.position.y();
  if (fix.heading_rad) out["heading_rad"] = *fix.heading_rad;
  out["cov"] = {fix.covariance(0, 0), fix.covariance(0, 1), fix.covariance(1, 1)};
  if (fix.crlb_rmse_m) out["crlb_rmse_m"] = *fix.crlb_rmse_m;
  out["residual_rad"] = fix.residual_rad;
  out["iterations"] = fix.iterations;
  out["method"] = std::string(positioning::to_string(fix.method));
  out["redundancy"] = fix.redundancy;
  if (!fix.assignment.empty()) {
    out["assignment"] = assignment_json(fix.assignment);
    out["assignments_tried"] = fix.assignments_tried;
    out["assignments_consistent"] = fix.assignments_consistent;
  }
  if (fix.runner_up) {
    out["runner_up"] = nlohmann::ordered_json{{"assignment", assignment_json(fix.runner_up->assignment)},
                        {"x", fix.runner_up->position.x()},
                        {"y", fix.runner_up->position.y()},
                        {"residual_rad", fix.runner_up->residual_rad},
                        {"consistent", fix.runner_up->consistent}};
    out["ambiguity_margin"] = *fix.ambiguity_margin;
  }
  return out;
}

nlohmann::ordered_json error_to_json(const json& id, std::string_view code, const std::string& message) {
  nlohmann::ordered_json out;
  if (!id.is_null()) out["id"] = id;
  out["ok"] = false;
  out["error"] = nlohmann::ordered_json{{"code", std::string(code)}, {"message", message}};
  return out;
}

}  // namespace swarm::cli
