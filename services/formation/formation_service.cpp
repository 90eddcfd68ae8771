#include "formation_service.hpp"

#include "flush.hpp"

#include "state_file.hpp"
#include "swarm/control/scenario_config.hpp"
#include "swarm/dds/convert.hpp"
#include "swarm/dds/service_main.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <memory>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <utility>

namespace swarm::formation_service {
namespace {

using Clock = dds::EventLoop::Clock;

// Secure, the muster waits long enough for a drone whose link to positioning is stuck (Fast DDS
// 2.9.1's SecurityManager race, docs/operations.md "Faults") to mend it: its watchdog makes a new participant
// after 4 s (swarm-drone --unmatched-timeout-ms), which authenticates in about 2 s. The wait ends
// as soon as every drone is heard, so only a mission with a drone unheard pays for it.
constexpr std::chrono::milliseconds kSecureMusterTimeout{10000};

control::MissionTiming timing(const FormationOptions& o) {
  control::MissionTiming t = o.timing;
  if (!dds::security_dir().empty()) t.muster_timeout = std::max(t.muster_timeout, kSecureMusterTimeout);
  return t;
}

msg::FormationPhase to_msg(control::MissionPhase p) {
  switch (p) {
    case control::MissionPhase::waiting_for_drones: return msg::PHASE_WAITING_FOR_DRONES;
    case control::MissionPhase::adjusting: return msg::PHASE_ADJUSTING;
    case control::MissionPhase::converged: return msg::PHASE_CONVERGED;
    case control::MissionPhase::failed: return msg::PHASE_FAILED;
    case control::MissionPhase::keeping_station: return msg::PHASE_KEEPING_STATION;
  }
  return msg::PHASE_FAILED;
}


}  // namespace

FormationService::FormationService(const scenario::Mission& mission, FormationOptions options)
    : mission_(control::formation_from_spec(mission.formation()), control::adjustment_config(mission), mission.stop().max_rounds(),
               timing(options)),
      options_(options) {
  if (!options_.await_peer.empty()) mission_.require_observer();
  dds::ParticipantOptions po;
  po.domain = options_.domain;
  po.name = "swarm-formation";
  po.user_data = "swarm-formation";
  po.identity = "formation";
  po.type_information = options_.type_information;
  participant_ = std::make_unique<dds::Participant>(po, [this](const dds::PeerEvent& e) { loop_.post([this, e] { on_peer(e); }); });
  schedules_.emplace(participant_->writer(dds::kEmitterSchedule));
  commands_.emplace(participant_->writer(dds::kMotionCommands));
  status_.emplace(participant_->writer(dds::kFormationStatus));
  // A round's estimates in one sample: each entry as it was one sample of its own.
  participant_->reader(dds::kPositionEstimates, [this](const msg::PositionEstimates& b, const auto&) {
    loop_.post([this, b = std::make_shared<const msg::PositionEstimates>(b)] {
      for (const auto& e : b->estimates()) on_estimate(e);
      if (b->round() == 0) on_muster_answer(*b);
    });
  });
  // Only for a resume without a state file: the drones' announcements name rounds an earlier
  // instance scheduled, also those no estimate came back for (a round that timed out empty).
  participant_->reader(dds::kEmitterAnnouncement, [this](const msg::EmitterAnnouncement& a, const auto&) {
    loop_.post([this, round = static_cast<int>(a.round())] {
      if (resumed_ || mission_.round() != 0 || round <= 0) return;
      history_round_ = std::max(history_round_, round);
    });
  });
}

FormationService::~FormationService() {
  const bool delivered = flush_last_samples(*status_, *commands_, *schedules_);
  if (!delivered) spdlog::warn("event=flush_timeout detail=\"some reader did not acknowledge the last samples\"");
  schedules_.reset();
  commands_.reset();
  status_.reset();
  participant_.reset();
}

void FormationService::on_peer(const dds::PeerEvent& e) {
  const bool joined = e.kind == dds::PeerEvent::joined;
  spdlog::debug("event=peer_{} guid={} user_data=\"{}\"", joined ? "joined" : "left", e.guid, e.user_data);
  if (!options_.await_peer.empty() && e.user_data == options_.await_peer) {
    observer_peer_ = joined;
    spdlog::info("event=observer_{} guid={}", joined ? "joined" : "left", e.guid);
    return;
  }
  if (e.user_data == "swarm-positioning") {
    mission_.positioning_present(joined);
    spdlog::info("event=positioning_{} guid={}", joined ? "joined" : "left", e.guid);
    return;
  }
  const std::vector<int> ids = dds::drone_ids(e.user_data);
  if (ids.empty()) return;
  if (joined) {
    drones_by_peer_[e.guid] = ids;
    for (int id : ids) {
      const bool back = mission_.lost().count(id) > 0;
      if (!mission_.drone_joined(id)) {
        if (!mission_.formation().slot(id)) spdlog::warn("event=unknown_drone drone={} guid={} detail=\"not in the formation; ignored\"", id, e.guid);
        continue;
      }
      if (back) spdlog::info("event=drone_back drone={}", id);
      spdlog::info("event=drone_joined drone={} guid={}", id, e.guid);
    }
  } else {
    for (int id : drones_lost_with(drones_by_peer_, e.guid)) {
      if (mission_.drone_lost(id)) spdlog::warn("event=drone_lost drone={} round={} guid={}", id, mission_.round(), e.guid);
    }
  }
}

void FormationService::on_estimate(const msg::PositionEstimate& e) {
  if (e.round() == 0) {  // the muster's answer: positioning hears this drone (counted in run())
    muster_answers_.insert(e.drone());
    return;
  }
  if (!resumed_ && mission_.round() == 0) return on_history(e);
  mission_.estimate(dds::to_report(e, mission_.formation()));  // stale or not asked for: ignored
}

void FormationService::resume_from_state_file() {
  std::error_code ec;
  if (options_.state_file.empty() || !std::filesystem::exists(options_.state_file, ec)) return;
  try {
    const control::MissionState state = read_state_file(options_.state_file, mission_.formation());
    resumed_ = mission_.resume(state);
    if (!state.reported) hold_rounds_ = {state.round};
    spdlog::info("event=resumed source=state_file round={} next_round={} beliefs={} emissions={} lost={}", state.round, state.round + 1,
                 state.beliefs.size(), state.emissions_total, fmt::join(state.lost, ","));
  } catch (const std::exception& e) {
    ++state_file_errors_;
    spdlog::error("event=state_file_rejected detail=\"{}\" total={}", e.what(), state_file_errors_);
  }
}

// A round-0 sample: the drones positioning hears (on_estimate); the answer to this instance's own
// muster also ends the history and names the newest round scheduled before it.
void FormationService::on_muster_answer(const msg::PositionEstimates& answer) {
  if (muster_stamp_ns_ == 0 || answer.muster_stamp_ns() != muster_stamp_ns_ || muster_answered_) return;
  muster_answered_ = true;
  if (!resumed_ && mission_.round() == 0) history_round_ = std::max(history_round_, static_cast<int>(answer.scheduled_round()));
}

// Estimates of rounds > 0 before this instance scheduled anything: positioning is serving a mission
// an earlier formation ran (its writer keeps the last rounds for late joiners). Gathered here;
// taken by resume_from_history once positioning answered this instance's muster.
void FormationService::on_history(const msg::PositionEstimate& e) {
  const control::EstimateReport r = dds::to_report(e, mission_.formation());
  if (!mission_.formation().slot(r.drone)) return;
  history_round_ = std::max(history_round_, r.round);
  estimated_round_ = std::max(estimated_round_, r.round);
  if (r.kind != control::EstimateReport::Kind::fix) return;
  auto& [round, fix] = history_fixes_[r.drone];
  if (r.round >= round) {
    round = r.round;
    fix = r.fix;
  }
}

// Continue after the newest round in the history (estimated, or announced by an emitter); the round
// after it might have been scheduled, so it is skipped too (a drone ignores a round number it has
// taken part in). Beliefs: each drone's newest fix; the others start from their slots as in a new
// mission. Emissions restart at 0.
void FormationService::resume_from_history() {
  if (resumed_ || !muster_answered_ || history_round_ == 0 || mission_.round() != 0) return;
  control::MissionState state;
  state.round = history_round_ + 1;
  for (const auto& [id, entry] : history_fixes_) {
    control::DroneBelief b;
    b.position = entry.second.estimate.position;
    b.covariance = entry.second.estimate.covariance;
    b.last_fix_round = entry.first;
    b.last_error_m = entry.second.estimate.slot_error_m;
    state.beliefs[id] = b;
  }
  resumed_ = mission_.resume(state);
  // Holds for every round an earlier instance may have scheduled without commanding it.
  if (resumed_)
    // (At most the command topic's depth of them: older ones would be evicted from its history.)
    for (int round = std::max({1, estimated_round_, history_round_ - 2}); round <= history_round_ + 1; ++round) hold_rounds_.push_back(round);
  if (resumed_)
    spdlog::info("event=resumed source=estimate_history round={} next_round={} beliefs={}", history_round_, state.round + 1,
                 state.beliefs.size());
}

// Resumed: the earlier instance may have died between a round's schedule and its commands, and a
// drone flies the previous round's command before it acts on a schedule (it would wait 2 s for it).
// A hold (zero displacement) for those rounds lets it go on; a drone ignores a command for a round
// it did not take part in or has flown already.
void FormationService::publish_holds(const control::RoundPlan& plan) {
  for (int round : std::exchange(hold_rounds_, {})) {
    std::map<int, positioning::Vec2> holds;
    for (const auto& [id, b] : plan.participants) holds[id] = positioning::Vec2::Zero();
    publish_commands(round, holds);
  }
}

// One sample for the round's commands, an entry per drone.
void FormationService::publish_commands(int round, const std::map<int, positioning::Vec2>& displacements) {
  msg::MotionCommands batch;
  batch.round(static_cast<std::uint32_t>(round));
  for (const auto& [id, displacement] : displacements) {
    msg::MotionCommand c;
    c.drone(id);
    c.round(static_cast<std::uint32_t>(round));
    c.kind(msg::COMMAND_DISPLACEMENT);
    c.displacement(dds::to_msg(displacement));
    batch.commands().push_back(c);
  }
  batch.stamp_ns(dds::now_ns());
  for (auto& c : batch.commands()) c.stamp_ns(batch.stamp_ns());
  commands_->write(batch);
}

void FormationService::save_state() {
  if (options_.state_file.empty()) return;
  try {
    write_state_file(options_.state_file, mission_.snapshot());
  } catch (const std::exception& e) {
    ++state_file_errors_;
    spdlog::error("event=state_file_error detail=\"{}\" total={}", e.what(), state_file_errors_);
  }
}

bool FormationService::links_ready() const {
  // Every discovered peer's endpoints matched on this side: a drone whose command reader is not
  // matched yet would miss its commands (positioning is the schedule's one extra reader).
  const auto peers = static_cast<int>(drones_by_peer_.size());
  return commands_->matched() >= peers && schedules_->matched() >= peers + 1;
}

std::int64_t FormationService::publish_plan(const control::RoundPlan& plan) {
  msg::EmitterSchedule s;
  s.round(static_cast<std::uint32_t>(plan.round));
  s.emitters(std::vector<std::int32_t>(plan.emitters.begin(), plan.emitters.end()));
  for (const auto& [id, b] : plan.participants) s.participants().push_back(dds::to_msg(id, b));
  s.stamp_ns(dds::now_ns());
  schedules_->write(s);
  return s.stamp_ns();
}

void FormationService::publish_status(int round, msg::FormationPhase phase, const std::vector<int>& emitters, const control::RoundReport* report) {
  msg::FormationStatus st;
  st.round(static_cast<std::uint32_t>(round));
  st.phase(phase);
  st.emitters(std::vector<std::int32_t>(emitters.begin(), emitters.end()));
  const auto& belief = mission_.controller().belief();
  const auto states = report ? report->states : mission_.states();
  std::map<int, const control::DroneEstimate*> assessed;  // this round's estimates, acted on or not
  if (report)
    for (const control::DroneEstimate& e : report->outcome.assessed) assessed[e.drone] = &e;
  for (const auto& [id, state] : states) {
    msg::DroneStatus d;
    d.drone(id);
    d.state(dds::to_msg(state));
    if (const auto b = belief.find(id); b != belief.end()) {
      d.estimate(dds::to_msg(b->second.position));
      d.estimated_error_m((*mission_.formation().slot(id) - b->second.position).norm());
    }
    if (const auto e = assessed.find(id); e != assessed.end()) {
      d.assessed(true);
      d.fix(dds::to_msg(e->second->position));
      d.protection_level_m(e->second->protection_level_m);
      d.integrity(dds::to_msg(e->second->integrity));
    }
    st.drones().push_back(d);
  }
  if (report) {
    st.max_estimated_error_m(report->outcome.max_estimated_error_m);
    st.cooperative(report->outcome.cooperative);
    st.converged(report->outcome.converged);
    st.unlocated(static_cast<std::uint32_t>(report->unlocated));
    st.outliers(static_cast<std::uint32_t>(report->outcome.outliers));
    st.alerts(static_cast<std::uint32_t>(report->outcome.alerts));
    st.unavailable(static_cast<std::uint32_t>(report->outcome.unavailable));
    st.reacquired(std::vector<std::int32_t>(report->outcome.reacquired.begin(), report->outcome.reacquired.end()));
  }
  st.emissions_total(static_cast<std::uint32_t>(mission_.emissions_total()));
  st.stamp_ns(dds::now_ns());
  status_->write(st);
}

void FormationService::publish_report(const control::RoundReport& r) {
  publish_commands(r.round, r.commands);
  publish_status(r.round, to_msg(r.phase), r.emitters, &r);
  spdlog::info("event=round round={} emitters={} estimates={}/{} latency_ms={:.3f} plan_ms={:.3f} max_estimated_error_m={:.3e} cooperative={} converged={} "
               "lost={} absent={}",
               r.round, fmt::join(r.emitters, ","), r.estimates_received, r.participants, r.latency_ms, r.plan_ms, r.outcome.max_estimated_error_m,
               r.outcome.cooperative, r.outcome.converged, r.lost, r.absent);
}

int FormationService::run() {
  spdlog::info("event=start domain={} formation=\"{}\" drones={} max_rounds={}", options_.domain, mission_.formation().describe(),
               mission_.formation().ids().size(), mission_.max_rounds());
  resume_from_state_file();
  if (!resumed_) publish_status(0, msg::PHASE_WAITING_FOR_DRONES, {}, nullptr);
  while (true) {
    mission_.links_ready(links_ready());
    // The awaited observer counts once its status reader is matched too, not at its discovery: on a
    // lossy link the endpoints can match seconds later, and a mission converged in two rounds would
    // end before any status reached the scorer. Only observers read the status.
    if (!options_.await_peer.empty()) mission_.observer_present(observer_peer_ && status_->matched() > 0);
    if (mustering_) mission_.muster_acknowledged(schedules_->wait_acknowledged(std::chrono::milliseconds(0)));
    resume_from_history();
    // The muster's answers count once positioning answered this instance's muster: a restarted
    // formation finds the running mission's answers in positioning's history just before that
    // mission's rounds, and would otherwise start a new round 1 (which positioning ignores as stale,
    // so its rounds time out) instead of resuming after them.
    if (!muster_answers_.empty() && muster_answered_) {
      for (int id : muster_answers_) mission_.muster_answered(id);
      muster_answers_.clear();
    }
    const control::Mission::Action a = mission_.next(Clock::now());
    for (int id : mission_.take_added()) spdlog::info("event=drone_added drone={} round={}", id, mission_.round() + (a.what == control::Mission::Do::schedule ? 0 : 1));
    switch (a.what) {
      case control::Mission::Do::wait:
        if (a.reason != control::MissionReason::none) spdlog::warn("event={}", control::reason_text(a.reason));
        if (!a.unheard.empty())
          spdlog::warn("event=muster_timeout unheard={} detail=\"positioning did not answer these drones' musters; starting anyway\"",
                       fmt::join(a.unheard, ","));
        // Sleep until the mission's next deadline, or until an event may let it progress. Timeouts it
        // does not hear of (discovery matches, the muster's acknowledgement) are polled.
        if (!loop_.run_until(std::min(a.until, Clock::now() + std::chrono::milliseconds(20)), [this] { return mission_.changed(); })) return 3;
        break;
      case control::Mission::Do::muster:
        muster_stamp_ns_ = publish_plan(a.plan);
        mustering_ = true;
        break;
      case control::Mission::Do::schedule:
        mustering_ = false;
        publish_holds(a.plan);
        save_state();  // before the schedule: a restart must not reuse this round number
        publish_plan(a.plan);
        break;
      case control::Mission::Do::report:
        publish_report(*a.report);
        save_state();
        if (a.reason != control::MissionReason::none) spdlog::info("event={}", control::reason_text(a.reason));
        break;
      case control::Mission::Do::quiet:
        // A silent round period: every drone holds (its hold tells a simulated drone the period passed).
        publish_report(*a.report);
        save_state();
        break;
      case control::Mission::Do::finished:
        if (a.report) {
          if (a.reason == control::MissionReason::join_timeout) {
            spdlog::warn("event=join_timeout absent={}", a.report->absent);
            publish_status(a.report->round, msg::PHASE_CONVERGED, a.report->emitters, &*a.report);
          } else {
            publish_report(*a.report);
          }
        }
        if (a.exit_code == 0) spdlog::info("event=converged round={} emissions={} lost={}", mission_.round(), mission_.emissions_total(), fmt::join(mission_.lost(), ","));
        else spdlog::error("event=failed round={} reason={} references_present={}", mission_.round(), control::reason_name(a.reason), mission_.references_present());
        // What the start was waiting for (a start that never comes is otherwise a mystery).
        if (a.reason == control::MissionReason::start_failed)
          spdlog::error("event=start_conditions peers={} commands_matched={} schedules_matched={} (needs peers + 1 with positioning) "
                        "observer_awaited={} observer_seen={} status_matched={} muster_acknowledged={}",
                        drones_by_peer_.size(), commands_->matched(), schedules_->matched(), !options_.await_peer.empty(), observer_peer_,
                        status_->matched(), schedules_->wait_acknowledged(std::chrono::milliseconds(0)));
        return a.exit_code;
    }
  }
}

}  // namespace swarm::formation_service
