// The emitter policy registry: a new policy is a file under policies/ and one entry here.
#include "swarm/control/emitter_policy.hpp"

#include "swarm/control/policies/crlb_greedy.hpp"
#include "swarm/control/policies/fixed_schedule.hpp"

#include <array>
#include <stdexcept>

namespace swarm::control {
namespace {

constexpr std::array kPolicies{
    PolicyRegistration{"crlb-greedy", "the emitters whose believed geometry predicts the smallest receiver error (Cramér-Rao bound)", true,
                       [](const Formation& f, const PolicyConfig& c) -> std::unique_ptr<EmitterPolicy> { return std::make_unique<CrlbGreedyPolicy>(f, c); }},
    PolicyRegistration{"fixed-schedule", "a fixed rotation through the formation in id order, for comparison", true,
                       [](const Formation& f, const PolicyConfig& c) -> std::unique_ptr<EmitterPolicy> {
                         return std::make_unique<FixedSchedulePolicy>(f, c.max_emitters);
                       }},
};

}  // namespace

std::span<const PolicyRegistration> emitter_policies() { return kPolicies; }

const PolicyRegistration* find_emitter_policy(std::string_view name) {
  for (const PolicyRegistration& p : kPolicies)
    if (p.name == name) return &p;
  return nullptr;
}

std::string emitter_policy_names() {
  std::string out;
  for (const PolicyRegistration& p : kPolicies) out += (out.empty() ? "" : ", ") + std::string(p.name);
  return out;
}

std::unique_ptr<EmitterPolicy> make_emitter_policy(std::string_view name, const Formation& formation, const PolicyConfig& config) {
  const PolicyRegistration* p = find_emitter_policy(name);
  if (!p) throw std::invalid_argument("no emitter policy named \"" + std::string(name) + "\" (registered: " + emitter_policy_names() + ")");
  return p->make(formation, config);
}

}  // namespace swarm::control
