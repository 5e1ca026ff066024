#include "lcm_bridge/planner_worker.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>

#include "planner/capsule_clearance.hpp"
#include "planner/guided_planner.hpp"
#include "planner/solve_times.hpp"
#include "rrr_msgs/plan_t.hpp"

namespace rrr {

PlannerWorker::PlannerWorker(const LoopConfig& config, SpscRing<planner::MeasuredState>& states,
                             SpscRing<planner::PlanMessage>& plans, lcm::LCM* lcm)
    : config_(config),
      states_(states),
      plans_(plans),
      lcm_(lcm),
      goal_(config.planner.goal_q),
      obstacles_(config.planner.obstacles),
      answer_(std::make_unique<planner::PlanMessage>()),
      last_plan_(std::make_unique<planner::Plan>()) {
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
  model_ = make_arm_model(config_.controller_robot);
  goal_model_ = make_arm_model(config_.controller_robot);
  newest_spheres_ = config_.planner.obstacles;
  report_.min_planned_clearance_m = std::numeric_limits<double>::infinity();
  if (auto why = goal_blocked(config_.planner.goal_q, 0.0))
    throw std::invalid_argument("planner.goal_q and planner.obstacles: " + *why);
}

PlannerWorker::~PlannerWorker() { stop(); }

void PlannerWorker::start() {
  thread_ = std::thread([this] { run(); });
}

void PlannerWorker::stop() {
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
  report_.guide_used = planner_->uses_guide();
  report_.guide_plans = planner_->guide_plans();
  report_.guide_blocked_replans = planner_->guide_blocked_replans();
  if (planner_->guide_plans() > 0) report_.guide = planner_->guide();
}

std::optional<std::string> PlannerWorker::offer_obstacles(const std::vector<planner::SphereObstacle>& spheres,
                                                          double t_given) {
  const int slots = config_.planner.settings.max_obstacles;
  if (static_cast<int>(spheres.size()) > slots) {
    return std::to_string(spheres.size()) + " obstacles, but the problem has " + std::to_string(slots) +
           " slots (planner.max_obstacles)";
  }
  if (auto e = planner::validate(spheres)) return e;
  // Given where they are at t_given; GuidedPlanner moves centres given at t = 0.
  std::vector<planner::SphereObstacle> at_zero = spheres;
  for (planner::SphereObstacle& o : at_zero) o.center -= t_given * o.velocity;
  std::lock_guard<std::mutex> lock(offered_mutex_);
  newest_spheres_ = at_zero;
  offered_ = std::move(at_zero);  // a newer set replaces one not yet taken
  return std::nullopt;
}

std::optional<std::string> PlannerWorker::goal_blocked(const JointVector& goal, double t) {
  const planner::NmpcPlanner& nmpc = planner_->nmpc();  // its geometry is fixed at construction
  std::lock_guard<std::mutex> lock(offered_mutex_);
  return planner::goal_blocked_by(goal_model_->frame_origins(goal), nmpc.segments(), nmpc.segment_radii(),
                                  nmpc.settings().tool_radius, newest_spheres_, t, nmpc.settings().clearance_margin);
}

bool PlannerWorker::last_plan_collides(double t) const {
  const planner::Plan& p = *last_plan_;
  if (p.empty()) return false;
  const planner::NmpcPlanner& nmpc = planner_->nmpc();
  // Its rest of the way, every 10 ms, against the spheres where they will be then.
  for (double tt = t; tt <= p.end_time() + 1e-9; tt += 0.01) {
    const JointVector q = p.sample(tt).q;
    if (planner::min_clearance(model_->frame_origins(q), nmpc.segments(), nmpc.segment_radii(),
                               nmpc.settings().tool_radius, obstacles_, tt) < 0.0) {
      return true;
    }
  }
  return false;
}

void PlannerWorker::take_news(const planner::MeasuredState& s) {
  if (s.resumed) {
    planner_->restart_cold();  // the planner was idle (a command had the arm): the last plan is no warm start
    ++report_.cold_starts;
  }
  if (s.goal_generation != goal_generation_) {
    goal_generation_ = s.goal_generation;
    goal_ = Eigen::Map<const Eigen::VectorXd>(s.goal, s.dof);
    ++report_.goals_taken;
    planner_->replan_guide();
  }
  std::optional<std::vector<planner::SphereObstacle>> news;
  {
    std::lock_guard<std::mutex> lock(offered_mutex_);
    news.swap(offered_);
  }
  if (news) {
    obstacles_ = std::move(*news);
    spheres_unconfirmed_ = true;  // until a plan around them is accepted
    ++report_.obstacle_sets_taken;
    planner_->replan_guide();
  }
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
  m.goal_generation = s.goal_generation;
  m.accepted = false;
  m.hold_now = false;
  planner::SolveReport r;
  const auto started = std::chrono::steady_clock::now();
  try {
    take_news(s);
    r = planner_->solve(s.t, q, qd, goal_, obstacles_, m.plan);
  } catch (const std::exception& e) {
    r.accepted = false;
    r.status = std::string("exception: ") + e.what();
  }
  ++report_.solves;
  const double solve_ms = 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  report_.solve_ms.push_back(solve_ms);
  if (r.accepted) {
    m.accepted = true;
    *last_plan_ = m.plan;
    spheres_unconfirmed_ = false;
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
    if (spheres_unconfirmed_ && last_plan_collides(s.t)) {
      m.hold_now = true;  // the loop would follow a plan made before these spheres into one of them
      ++report_.collision_holds;
    }
    if (refused_in_row_ % config_.planner.hold_after_refused == 0) {
      planner_->restart_cold();  // a real-time iteration does not recover by itself: the next solve starts cold
      ++report_.cold_starts;
    }
  }
  // Offline the loop waits for this answer: it must arrive.
  while (!plans_.try_push(m)) {
    if (!config_.offline) {
      ++report_.answers_dropped;
      break;
    }
    if (stop_.load(std::memory_order_acquire)) return;
    std::this_thread::yield();
  }
  // After the answer, so the loop never waits for the telemetry.
  publish_plan(s, r, m.accepted ? &m.plan : nullptr, solve_ms);
}

void PlannerWorker::publish_plan(const planner::MeasuredState& s, const planner::SolveReport& r,
                                 const planner::Plan* plan, double solve_ms) {
  if (!lcm_) return;
  rrr_msgs::plan_t msg;
  msg.utime = std::chrono::duration_cast<std::chrono::microseconds>(
                  std::chrono::system_clock::now().time_since_epoch()).count();
  msg.answers_tick = s.tick;
  msg.t0 = s.t;
  msg.solve_index = report_.solves - 1;
  msg.accepted = r.accepted;
  msg.status = r.status;
  msg.iterations = r.iterations;
  msg.solve_ms = solve_ms;
  msg.min_clearance_m = r.min_clearance_m;
  msg.dynamics_violation = r.dynamics_violation;
  msg.torque_violation_Nm = r.torque_violation_Nm;
  msg.bound_violation = r.bound_violation;
  const int n = s.dof;
  msg.num_joints = n;
  msg.goal.assign(goal_.data(), goal_.data() + n);
  const JointVector& target = planner_->last_target();  // this solve's (the goal if it threw before choosing)
  if (target.size() == n) msg.sub_goal.assign(target.data(), target.data() + n);
  else msg.sub_goal = msg.goal;
  msg.num_nodes = plan ? plan->horizon + 1 : 0;
  msg.dt = plan ? plan->dt : config_.planner.settings.dt;
  for (int k = 0; k < msg.num_nodes; ++k) {
    const JointVector qk = plan->q.col(k).head(n);
    msg.q.emplace_back(qk.data(), qk.data() + n);
    msg.qd.emplace_back(plan->qd.col(k).data(), plan->qd.col(k).data() + n);
    const Eigen::Vector3d p = model_->tip_pose(qk).position;
    msg.tool_path.push_back({p.x(), p.y(), p.z()});
  }
  msg.num_obstacles = static_cast<int>(obstacles_.size());
  for (const planner::SphereObstacle& o : obstacles_) {
    const Eigen::Vector3d c = o.center + s.t * o.velocity;
    msg.obstacle_center.push_back({c.x(), c.y(), c.z()});
    msg.obstacle_radius.push_back(o.radius);
  }
  if (lcm_->publish(config_.lcm.plan_channel, &msg) == 0) ++report_.plans_published;
  else ++report_.plan_publish_failures;
}

nlohmann::json planner_summary_json(const LoopConfig& c, const LoopResult& r, const PlannerReport& p) {
  const LoopResult::Planning& l = r.planning;
  // The goal (the last one given) is the run's only when the planner moved
  // the arm at the end.
  const bool drove = c.planner.follow && l.following_at_end;
  const JointVector goal = l.goal_q.size() == r.final_state.q.size() ? l.goal_q : c.planner.goal_q;
  const double goal_error = (r.final_state.q - goal).cwiseAbs().maxCoeff();
  nlohmann::json refused = nlohmann::json::object();
  for (const auto& [status, count] : p.refused_by_status) refused[status] = count;
  nlohmann::json guide = {{"used", p.guide_used}, {"plans", p.guide_plans}, {"blocked_replans", p.guide_blocked_replans}};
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
          {"goals_applied", l.goals_applied},
          {"goals_taken", p.goals_taken},
          {"old_goal_plans", l.old_goal_plans},
          {"obstacle_sets_taken", p.obstacle_sets_taken},
          {"goal_q", std::vector<double>(goal.data(), goal.data() + goal.size())},
          {"following_at_end", l.following_at_end},
          {"plans_published", p.plans_published},
          {"plan_publish_failures", p.plan_publish_failures},
          {"solves", p.solves},
          {"accepted", p.accepted},
          {"refused", p.refused},
          {"refused_by_status", refused},
          {"max_refused_in_row", p.max_refused_in_row},
          {"held", p.held},
          {"holds", p.holds},
          {"cold_starts", p.cold_starts},
          {"collision_holds", l.collision_holds},
          {"solve_ms", {{"median", planner::nearest_rank_percentile(p.solve_ms, 0.5)}, {"p99", planner::nearest_rank_percentile(p.solve_ms, 0.99)},
                        {"max", planner::nearest_rank_percentile(p.solve_ms, 1.0)}}},
          {"min_planned_clearance_m", std::isfinite(p.min_planned_clearance_m) ? nlohmann::json(p.min_planned_clearance_m)
                                                                              : nlohmann::json(nullptr)},
          {"guide", guide},
          {"goal_error_rad", drove ? nlohmann::json(goal_error) : nlohmann::json(nullptr)},
          {"reached", drove ? nlohmann::json(goal_error < 1e-3) : nlohmann::json(nullptr)}};
}

}  // namespace rrr
