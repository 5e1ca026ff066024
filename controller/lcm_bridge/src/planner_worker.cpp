#include "lcm_bridge/planner_worker.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>

#include "planner/guided_planner.hpp"
#include "planner/solve_times.hpp"

namespace rrr {

PlannerWorker::PlannerWorker(const LoopConfig& config, SpscRing<planner::MeasuredState>& states,
                             SpscRing<planner::PlanMessage>& plans)
    : config_(config), states_(states), plans_(plans), answer_(std::make_unique<planner::PlanMessage>()) {
  // The controller's model of the arm, with the run's limits (config "limits"),
  // which are the ones the loop saturates and faults on; the plan's torque
  // within planner.torque_share of them (the feedback's headroom).
  RobotDescription arm = config_.controller_robot;
  for (int j = 0; j < arm.dof(); ++j) {
    arm.joints[j].tau_max = config_.planner.torque_share * config_.limits.tau_max[j];
    arm.joints[j].q_min = config_.limits.q_min[j];
    arm.joints[j].q_max = config_.limits.q_max[j];
    arm.joints[j].qd_max = config_.limits.qd_max[j];
  }
  planner_ = std::make_unique<planner::GuidedPlanner>(arm, config_.planner.settings, config_.planner.guide);
  report_.min_planned_clearance_m = std::numeric_limits<double>::infinity();
}

PlannerWorker::~PlannerWorker() { stop(); }

void PlannerWorker::start() {
  thread_ = std::thread([this] { run(); });
}

void PlannerWorker::stop() {
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
  report_.guide_used = planner_->uses_guide();
  if (planner_->guide_planned()) report_.guide = planner_->guide();
}

void PlannerWorker::run() {
  planner::MeasuredState s, newer;
  while (!stop_.load(std::memory_order_acquire)) {
    if (!states_.try_pop(s)) {
      // Offline the loop waits for the answer: yield; in real time poll at
      // 0.2 ms, a small part of a 50 ms planner period.
      if (config_.offline) std::this_thread::yield();
      else std::this_thread::sleep_for(std::chrono::microseconds(200));
      continue;
    }
    if (!config_.offline) {
      while (states_.try_pop(newer)) {  // behind: only the newest state matters
        ++report_.states_skipped;
        s = newer;
      }
    }
    solve_from(s);
  }
}

void PlannerWorker::solve_from(const planner::MeasuredState& s) {
  const int n = s.dof;
  const JointVector q = Eigen::Map<const Eigen::VectorXd>(s.q, n);
  const JointVector qd = Eigen::Map<const Eigen::VectorXd>(s.qd, n);
  planner::PlanMessage& m = *answer_;
  m.answers_tick = s.tick;
  m.accepted = false;
  planner::SolveReport r;
  const auto started = std::chrono::steady_clock::now();
  try {
    r = planner_->solve(s.t, q, qd, config_.planner.goal_q, config_.planner.obstacles, m.plan);
  } catch (const std::exception& e) {
    r.accepted = false;
    r.status = std::string("exception: ") + e.what();
  }
  ++report_.solves;
  report_.solve_ms.push_back(1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
  if (r.accepted) {
    m.accepted = true;
    ++report_.accepted;
    refused_in_row_ = 0;
    report_.min_planned_clearance_m = std::min(report_.min_planned_clearance_m, r.min_clearance_m);
  } else {
    ++report_.refused;
    ++report_.refused_by_status[r.status];
    ++refused_in_row_;
    report_.max_refused_in_row = std::max(report_.max_refused_in_row, refused_in_row_);
    if (refused_in_row_ == config_.planner.hold_after_refused) ++report_.holds;
    if (refused_in_row_ == config_.planner.hold_after_refused && report_.held.empty()) {
      char t[32];
      std::snprintf(t, sizeof t, "%.3f", s.t);
      report_.held = std::to_string(refused_in_row_) + " refused solves in a row by t = " + t +
                     " s (last: " + r.status + "): following the last plan, which ends at rest";
    }
  }
  // Offline the loop waits for this answer: it must arrive.
  while (!plans_.try_push(m)) {
    if (!config_.offline) {
      ++report_.answers_dropped;
      return;
    }
    if (stop_.load(std::memory_order_acquire)) return;
    std::this_thread::yield();
  }
}

nlohmann::json planner_summary_json(const LoopConfig& c, const LoopResult& r, const PlannerReport& p) {
  const LoopResult::Planning& l = r.planning;
  // The goal is the run's only when the planner moved the arm to the end.
  const bool drove = c.planner.follow && l.released_tick < 0;
  const double goal_error = (r.final_state.q - c.planner.goal_q).cwiseAbs().maxCoeff();
  nlohmann::json refused = nlohmann::json::object();
  for (const auto& [status, count] : p.refused_by_status) refused[status] = count;
  nlohmann::json guide = {{"used", p.guide_used}};
  if (p.guide_used) {
    guide["found"] = p.guide.found;
    guide["status"] = p.guide.status;
    guide["length_rad"] = p.guide.length;
    guide["waypoints"] = static_cast<long>(p.guide.waypoints.size());
  }
  return {{"rate_hz", c.planner.rate_hz},
          {"horizon", c.planner.settings.horizon},
          {"dt_s", c.planner.settings.dt},
          {"obstacle_mode", planner::to_string(c.planner.settings.obstacle_mode)},
          {"solve_mode", planner::to_string(c.planner.settings.solve_mode)},
          {"obstacles", static_cast<long>(c.planner.obstacles.size())},
          {"states_handed", l.states_handed},
          {"states_dropped", l.states_dropped},
          {"states_skipped", p.states_skipped},
          {"answers", l.answers},
          {"answers_dropped", p.answers_dropped},
          {"late_answers", l.late_answers},
          {"follow", c.planner.follow},
          {"plans_followed", l.plans_followed},
          {"plans_shadowed", l.plans_shadowed},
          {"stale_plans", l.stale_plans},
          {"first_plan_s", l.first_plan_t},
          {"released_tick", l.released_tick},
          {"solves", p.solves},
          {"accepted", p.accepted},
          {"refused", p.refused},
          {"refused_by_status", refused},
          {"max_refused_in_row", p.max_refused_in_row},
          {"held", p.held},
          {"holds", p.holds},
          {"solve_ms", {{"median", planner::nearest_rank_percentile(p.solve_ms, 0.5)}, {"p99", planner::nearest_rank_percentile(p.solve_ms, 0.99)},
                        {"max", planner::nearest_rank_percentile(p.solve_ms, 1.0)}}},
          {"min_planned_clearance_m", std::isfinite(p.min_planned_clearance_m) ? nlohmann::json(p.min_planned_clearance_m)
                                                                              : nlohmann::json(nullptr)},
          {"guide", guide},
          {"goal_error_rad", drove ? nlohmann::json(goal_error) : nlohmann::json(nullptr)},
          {"reached", drove ? nlohmann::json(goal_error < 1e-3) : nlohmann::json(nullptr)}};
}

}  // namespace rrr
