#include "formation_service.hpp"

#include "swarm/control/scenario_config.hpp"
#include "swarm/dds/convert.hpp"
#include "swarm/dds/service_main.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <iterator>
#include <stdexcept>
#include <thread>

namespace swarm::formation_service {
namespace {

using Clock = dds::EventLoop::Clock;

// "swarm-drone ids=1,2,3" → {1, 2, 3}; anything else → {}.
std::vector<int> drone_ids(const std::string& user_data) {
  constexpr std::string_view prefix = "swarm-drone ids=";
  if (user_data.rfind(prefix, 0) != 0) return {};
  try {
    return dds::parse_id_list(user_data.substr(prefix.size()));
  } catch (const std::invalid_argument&) {
    return {};
  }
}

}  // namespace

FormationService::FormationService(const scenario::Scenario& scenario, FormationOptions options)
    : scenario_(scenario),
      controller_(control::formation_from_spec(scenario.formation()), control::adjustment_config(scenario)),
      options_(options),
      max_rounds_(scenario.stop().max_rounds()) {
  dds::ParticipantOptions po;
  po.domain = options_.domain;
  po.name = "swarm-formation";
  po.user_data = "swarm-formation";
  po.type_information = options_.type_information;
  participant_ = std::make_unique<dds::Participant>(po, [this](const dds::PeerEvent& e) { loop_.post([this, e] { on_peer(e); }); });
  schedules_.emplace(participant_->writer(dds::kEmitterSchedule));
  commands_.emplace(participant_->writer(dds::kMotionCommand));
  status_.emplace(participant_->writer(dds::kFormationStatus));
  participant_->reader(dds::kPositionEstimate, [this](const msg::PositionEstimate& e, const auto&) { loop_.post([this, e] { on_estimate(e); }); });
  // Nobody is planned with until discovery shows them.
  for (int id : controller_.formation().ids()) controller_.remove_drone(id);
}

FormationService::~FormationService() {
  // The last round's commands and final status must reach everyone before the participant goes.
  constexpr auto kFlush = std::chrono::milliseconds(2000);
  const bool delivered = commands_->wait_acknowledged(kFlush) && status_->wait_acknowledged(kFlush) && schedules_->wait_acknowledged(kFlush);
  if (!delivered) spdlog::warn("event=flush_timeout detail=\"some reader did not acknowledge the last samples\"");
  schedules_.reset();
  commands_.reset();
  status_.reset();
  participant_.reset();
}

void FormationService::on_peer(const dds::PeerEvent& e) {
  if (e.user_data == "swarm-positioning") {
    positioning_present_ = e.kind == dds::PeerEvent::joined;
    spdlog::info("event=positioning_{} guid={}", e.kind == dds::PeerEvent::joined ? "joined" : "left", e.guid);
    return;
  }
  const std::vector<int> ids = drone_ids(e.user_data);
  if (ids.empty()) return;
  if (e.kind == dds::PeerEvent::joined) {
    drones_by_peer_[e.guid] = ids;
    for (int id : ids) {
      if (!controller_.formation().slot(id)) {
        spdlog::warn("event=unknown_drone drone={} guid={} detail=\"not in the formation; ignored\"", id, e.guid);
        continue;
      }
      present_.insert(id);
      if (lost_.erase(id)) spdlog::info("event=drone_back drone={}", id);
      spdlog::info("event=drone_joined drone={} guid={}", id, e.guid);
    }
  } else {
    const auto it = drones_by_peer_.find(e.guid);
    if (it == drones_by_peer_.end()) return;
    for (int id : it->second) {
      if (!present_.erase(id)) continue;
      lost_.insert(id);
      spdlog::warn("event=drone_lost drone={} round={} guid={}", id, round_, e.guid);
    }
    drones_by_peer_.erase(it);
  }
}

void FormationService::on_estimate(const msg::PositionEstimate& e) {
  if (e.round() == 0) {  // the muster's answer: positioning hears this drone
    heard_.insert(e.drone());
    return;
  }
  if (static_cast<int>(e.round()) != round_ || !participants_.count(e.drone())) return;  // stale, or not asked for
  estimates_[e.drone()] = e;
}

bool FormationService::wait(Clock::time_point until) { return loop_.run_until(until); }

bool FormationService::references_present() const {
  const auto& trusted = controller_.config().trusted;
  return std::all_of(trusted.begin(), trusted.end(), [&](int id) { return present_.count(id) > 0; });
}

bool FormationService::wait_for_start() {
  const auto deadline = Clock::now() + options_.start_timeout;
  const std::size_t all = controller_.formation().ids().size();
  auto ready = [&] {
    // Everyone (or, after the start timeout, the references) discovered, and their endpoints matched:
    // a drone whose command reader is not matched yet would miss its commands.
    const std::size_t peers = drones_by_peer_.size();
    const bool matched = commands_->matched() >= static_cast<int>(peers) && schedules_->matched() >= static_cast<int>(peers) + 1;
    return positioning_present_ && matched && (present_.size() == all || (Clock::now() >= deadline && references_present()));
  };
  publish_status(0, msg::PHASE_WAITING_FOR_DRONES, {}, nullptr);
  const auto give_up = deadline + options_.join_timeout;
  while (!ready()) {
    if (Clock::now() >= give_up) {
      spdlog::error("event=start_failed positioning={} drones_present={} references_present={}", positioning_present_, present_.size(),
                    references_present());
      return false;
    }
    if (!wait(Clock::now() + std::chrono::milliseconds(20))) return false;
  }
  // The matches above are this side's view only. A peer that has not yet matched our writers back
  // (its discovery of us lost a packet: Fast DDS repairs endpoint discovery on a 1 s heartbeat) drops
  // what we send and ignores our heartbeats until it does, so round 1 would reach it seconds late.
  // A reader acknowledges only writers it has matched: the muster, a round-0 schedule that nobody
  // acts on, is acknowledged once every peer can hear us (after 3 s the mission starts as is).
  // The other way round, positioning answers each drone's round-0 measurement with a round-0
  // estimate (drone -> positioning -> formation): the links round 1 needs, all matched both ways.
  publish_schedule(0, {});
  const auto muster_until = Clock::now() + std::chrono::seconds(3);
  auto all_heard = [&] { return std::includes(heard_.begin(), heard_.end(), present_.begin(), present_.end()); };
  auto acknowledged = [&] { return schedules_->wait_acknowledged(std::chrono::milliseconds(0)); };
  while (!(acknowledged() && all_heard()) && Clock::now() < muster_until)
    if (!wait(Clock::now() + std::chrono::milliseconds(20))) return false;
  if (!acknowledged()) spdlog::warn("event=muster_timeout detail=\"some readers did not acknowledge the round-0 schedule; starting anyway\"");
  if (!all_heard()) {
    std::vector<int> unheard;
    std::set_difference(present_.begin(), present_.end(), heard_.begin(), heard_.end(), std::back_inserter(unheard));
    spdlog::warn("event=muster_timeout unheard={} detail=\"positioning did not answer these drones' musters; starting anyway\"", fmt::join(unheard, ","));
  }
  // Commands go out on another writer: a short settle for the last endpoint matches.
  wait(Clock::now() + std::chrono::milliseconds(100));
  return !loop_.stopped();
}

void FormationService::apply_membership() {
  for (int id : lost_)
    if (planned_.erase(id)) controller_.remove_drone(id);
  for (int id : present_)
    if (planned_.insert(id).second) {
      controller_.add_drone(id);
      if (round_ > 0) spdlog::info("event=drone_added drone={} round={}", id, round_ + 1);
    }
}

void FormationService::publish_schedule(int round, const std::vector<int>& emitters) {
  msg::EmitterSchedule s;
  s.round(static_cast<std::uint32_t>(round));
  s.emitters(std::vector<std::int32_t>(emitters.begin(), emitters.end()));
  for (const auto& [id, b] : controller_.belief()) s.participants().push_back(dds::to_msg(id, b));
  s.stamp_ns(dds::now_ns());
  schedules_->write(s);
}

void FormationService::publish_status(int round, msg::FormationPhase phase, const std::vector<int>& emitters, const control::RoundOutcome* outcome) {
  msg::FormationStatus st;
  st.round(static_cast<std::uint32_t>(round));
  st.phase(phase);
  st.emitters(std::vector<std::int32_t>(emitters.begin(), emitters.end()));
  const auto& belief = controller_.belief();
  for (int id : controller_.formation().ids()) {
    msg::DroneStatus d;
    d.drone(id);
    msg::DroneState state = msg::DRONE_ABSENT;
    if (lost_.count(id)) state = msg::DRONE_LOST;
    else if (const auto it = last_state_.find(id); it != last_state_.end() && belief.count(id)) state = it->second;
    else if (belief.count(id)) state = msg::DRONE_UNLOCATED;
    d.state(state);
    if (const auto b = belief.find(id); b != belief.end()) {
      d.estimate(dds::to_msg(b->second.position));
      d.estimated_error_m((*controller_.formation().slot(id) - b->second.position).norm());
    }
    st.drones().push_back(d);
  }
  if (outcome) {
    st.max_estimated_error_m(outcome->max_estimated_error_m);
    st.cooperative(outcome->cooperative);
    st.converged(outcome->converged);
  }
  st.emissions_total(static_cast<std::uint32_t>(emissions_total_));
  st.unlocated(static_cast<std::uint32_t>(std::count_if(last_state_.begin(), last_state_.end(), [&](const auto& kv) {
    return participants_.count(kv.first) && kv.second == msg::DRONE_UNLOCATED;
  })));
  st.stamp_ns(dds::now_ns());
  status_->write(st);
}

int FormationService::run() {
  spdlog::info("event=start domain={} formation=\"{}\" drones={} max_rounds={}", options_.domain, controller_.formation().describe(),
               controller_.formation().ids().size(), max_rounds_);
  if (!wait_for_start()) return loop_.stopped() ? 3 : 1;
  apply_membership();
  auto join_deadline = Clock::now() + options_.join_timeout;
  std::vector<int> emitters;
  for (int round = 1; round <= max_rounds_; ++round) {
    const auto round_start = Clock::now();
    round_ = round;
    emitters = controller_.schedule(round);
    participants_.clear();
    for (const auto& [id, b] : controller_.belief()) participants_.insert(id);
    estimates_.clear();
    publish_schedule(round, emitters);
    emissions_total_ += static_cast<int>(emitters.size());

    // One estimate per participant, or the timeout. The round latency runs from the schedule's
    // write to the last estimate's arrival (what bench/dds_round_latency reports).
    const auto scheduled = Clock::now();
    const auto timeout = scheduled + options_.round_timeout;
    if (!loop_.run_until(timeout, [&] { return estimates_.size() >= participants_.size(); })) return 3;
    const double latency_ms = std::chrono::duration<double, std::milli>(Clock::now() - scheduled).count();

    control::RoundEstimates est;
    est.round = round;
    last_state_.clear();
    for (int id : participants_) {
      const auto it = estimates_.find(id);
      if (it == estimates_.end()) {
        last_state_[id] = msg::DRONE_UNLOCATED;
        ++est.rejected["no_estimate"];
        continue;
      }
      const msg::PositionEstimate& e = it->second;
      if (e.status() == msg::ESTIMATE_OK) {
        est.fixes.push_back(dds::from_msg(e, controller_.formation()));
        est.cooperative = est.cooperative || e.method() == msg::METHOD_COOPERATIVE;
        last_state_[id] = msg::DRONE_OK;
      } else if (e.status() == msg::ESTIMATE_REFERENCE) {
        last_state_[id] = msg::DRONE_OK;
      } else {
        last_state_[id] = msg::DRONE_UNLOCATED;
        ++est.rejected[std::string(dds::status_name(e.status()))];
      }
    }
    const control::RoundOutcome outcome = controller_.apply(est);

    // Every participant gets a command (zero = hold), so each drone knows its round is over.
    std::map<int, positioning::Vec2> displacement;
    for (const control::MotionCommand& c : outcome.commands) displacement[c.drone] = c.displacement;
    for (int id : participants_) {
      msg::MotionCommand c;
      c.drone(id);
      c.round(static_cast<std::uint32_t>(round));
      c.kind(msg::COMMAND_DISPLACEMENT);
      const auto it = displacement.find(id);
      c.displacement(dds::to_msg(it == displacement.end() ? positioning::Vec2(positioning::Vec2::Zero()) : it->second));
      c.heading_rad(0.0);
      c.stamp_ns(dds::now_ns());
      commands_->write(c);
    }

    apply_membership();  // lost drones leave the plan, late ones join it, from the next round on
    const std::size_t absent = controller_.formation().ids().size() - present_.size() - lost_.size();
    const bool converged = outcome.converged && !controller_.belief().empty();
    const bool references = references_present();
    msg::FormationPhase phase = msg::PHASE_ADJUSTING;
    if (!references) phase = msg::PHASE_FAILED;
    else if (converged && absent == 0) phase = msg::PHASE_CONVERGED;
    else if (round == max_rounds_) phase = msg::PHASE_FAILED;
    publish_status(round, phase, emitters, &outcome);
    spdlog::info("event=round round={} emitters={} estimates={}/{} latency_ms={:.3f} max_estimated_error_m={:.3e} cooperative={} converged={} "
                 "lost={} absent={}",
                 round, fmt::join(emitters, ","), estimates_.size(), participants_.size(), latency_ms, outcome.max_estimated_error_m,
                 outcome.cooperative, outcome.converged, lost_.size(), absent);
    if (phase == msg::PHASE_CONVERGED) {
      spdlog::info("event=converged round={} emissions={} lost={}", round, emissions_total_, fmt::join(lost_, ","));
      return 0;
    }
    if (phase == msg::PHASE_FAILED) {
      spdlog::error("event=failed round={} references_present={}", round, references);
      return 1;
    }
    // Converged but someone has not shown up yet: stay silent (no emissions) until they do.
    if (converged && absent > 0) {
      spdlog::info("event=holding absent={} detail=\"converged; waiting for absent drones before the next round\"", absent);
      while (controller_.formation().ids().size() - present_.size() - lost_.size() > 0 && Clock::now() < join_deadline) {
        if (!wait(Clock::now() + std::chrono::milliseconds(20))) return 3;
        apply_membership();
        if (planned_.size() > participants_.size()) break;
      }
      if (Clock::now() >= join_deadline && planned_.size() == participants_.size()) {
        spdlog::warn("event=join_timeout absent={}", controller_.formation().ids().size() - present_.size() - lost_.size());
        publish_status(round, msg::PHASE_CONVERGED, emitters, &outcome);
        return 0;
      }
    }
    if (!wait(round_start + options_.round_period)) return 3;
    apply_membership();
  }
  return 1;
}

}  // namespace swarm::formation_service
