#pragma once
// Builds LocateRequests from a true receiver position and the believed emitter slots, so a test reads
// like the situation it checks.

#include "contest_geometry.hpp"
#include "swarm/positioning/geometry.hpp"
#include "swarm/positioning/locate.hpp"

#include <string>
#include <utility>
#include <vector>

namespace swarm::testing {

using positioning::LocateRequest;
using positioning::SourceRef;

class RequestBuilder {
 public:
  explicit RequestBuilder(positioning::Vec2 receiver, double heading_rad = 0.0) : receiver_(receiver), heading_(heading_rad) {}

  // A known emitter whose believed position is also its true one.
  RequestBuilder& known(int id, positioning::Vec2 at) {
    request_.emitters.push_back({id, at});
    sources_.emplace_back(id, at);
    return *this;
  }
  RequestBuilder& known_slots(std::initializer_list<int> ids) {
    for (int id : ids) known(id, nominal_slot(id));
    return *this;
  }
  // An anonymous signal truly emitted from `at`.
  RequestBuilder& anonymous(const std::string& name, positioning::Vec2 at) {
    sources_.emplace_back(name, at);
    return *this;
  }
  RequestBuilder& candidate_slots(std::initializer_list<int> ids) {
    for (int id : ids) request_.candidates.push_back({id, nominal_slot(id)});
    return *this;
  }
  RequestBuilder& prior(positioning::Vec2 at, double radius_m = 20.0) {
    request_.prior = positioning::Prior{at, radius_m};
    return *this;
  }
  RequestBuilder& sigma(double rad) {
    request_.sigma_rad = rad;
    return *this;
  }

  // Noise-free pair angles between every two sources.
  LocateRequest angles() const {
    LocateRequest r = request_;
    for (std::size_t i = 0; i < sources_.size(); ++i)
      for (std::size_t j = i + 1; j < sources_.size(); ++j)
        r.angles.push_back({sources_[i].first, sources_[j].first,
                            positioning::subtended_angle(receiver_, sources_[i].second, sources_[j].second)});
    return r;
  }
  // Noise-free body-frame bearings to every source.
  LocateRequest bearings() const {
    LocateRequest r = request_;
    for (const auto& [ref, at] : sources_)
      r.bearings.push_back({ref, positioning::wrap_angle(positioning::bearing_to(receiver_, at) - heading_)});
    return r;
  }

 private:
  positioning::Vec2 receiver_;
  double heading_;
  LocateRequest request_;
  std::vector<std::pair<SourceRef, positioning::Vec2>> sources_;
};

}  // namespace swarm::testing
