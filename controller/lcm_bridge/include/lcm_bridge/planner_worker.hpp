#pragma once
/// \file planner_worker.hpp
/// The planner thread of rrr_control (config.planner.enabled): it takes the
/// measured states the loop hands over (one every planner period), solves
/// the NMPC from each (controller/planner/guided_planner.hpp) towards the
/// goal, or the global guide's sub-goal, and answers each state it solves
/// from with a PlanMessage: the plan, or "refused" (the loop keeps its last
/// plan).
///
///   input:  SpscRing<MeasuredState>  loop -> worker (t s, q rad, qd rad/s)
///   output: SpscRing<PlanMessage>    worker -> loop
///   input:  offer_obstacles()        new spheres (obstacles_t), from the command thread
///   output: plan_t on lcm.plan_channel after each solve (when given an LCM)
///   report: solves, accepted, refused by reason, refused in a row, solve
///           times (ms), the guide, and why the run held (if it did)
///
/// Real time: when it falls behind, it solves from the newest state only
/// (the older ones are counted as skipped and get no answer). Offline:
/// every state, in order, each answered, so a run is deterministic. Never
/// on the loop's thread: building the problem and each solve allocate. A
/// solve that throws is a refusal with the exception's text.
///
/// A new goal comes with the measured state (MeasuredState::goal_generation,
/// set by the loop when it applies a planner goal); new spheres through
/// offer_obstacles(). Either is taken at the next solve, and the global
/// guide is planned again there, from that state.
///
/// Cold starts: a real-time iteration warm-starts from the last plan shifted,
/// which only helps when the state is near it. The next solve converges
/// fully from rest (NmpcPlanner::reset) at the first state after the planner
/// was idle (MeasuredState::resumed: a command had the arm), and after each
/// `hold_after_refused` refusals in a row.
///
/// New spheres: until a plan around them is accepted, each refusal checks the
/// last accepted plan against them (every 10 ms of its rest); if it would hit
/// one, the answer says so (PlanMessage::hold_now) and the loop stops where
/// it is instead of following it.

#include <lcm/lcm-cpp.hpp>

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "loop/loop_config.hpp"
#include "loop/loop_result.hpp"
#include "loop/spsc_ring.hpp"
#include "planner/guide_path.hpp"
#include "planner/plan_exchange.hpp"

namespace rrr {

namespace planner {
class GuidedPlanner;
struct SolveReport;
}

/// What the planner thread did, read after stop().
struct PlannerReport {
  long solves = 0;
  long accepted = 0;
  long refused = 0;
  std::map<std::string, long> refused_by_status;  ///< the solver's status, or why the plan was refused
  long max_refused_in_row = 0;
  long states_skipped = 0;    ///< real time: older states passed over for a newer one
  long answers_dropped = 0;   ///< answers lost to a full ring (real time)
  /// Wall time of each sample, ms: the NMPC's solve, its checks, and at the
  /// first sample the guide's search.
  std::vector<double> solve_ms;
  /// The first time `hold_after_refused` solves in a row were refused, when
  /// and why; `holds` counts such runs of refusals. The loop keeps
  /// following the last plan, which ends at rest within its horizon.
  std::string held;
  long holds = 0;
  double min_planned_clearance_m = 0.0;  ///< over the accepted plans' checked points, m (+inf: no obstacles)
  bool guide_used = false;
  planner::GuidePath guide;  ///< the last guide planned
  long guide_plans = 0;      ///< guide searches: the first solve's, then one per new goal or sphere set
  long guide_blocked_replans = 0;  ///< of which: a moving sphere came onto the guide's path ahead
  long goals_taken = 0;      ///< new goals (planner_goal_t, applied by the loop) taken at a solve
  long obstacle_sets_taken = 0;  ///< sphere sets (obstacles_t) taken at a solve
  long cold_starts = 0;          ///< solves restarted cold: after a command had the arm, or refusals in a row (not the first)
  long collision_holds = 0;      ///< refusals answered "hold now": the last plan hits spheres that came since
  long plans_published = 0;      ///< plan_t messages published
  long plan_publish_failures = 0;
};

class PlannerWorker {
 public:
  /// Builds the NMPC for the controller's model (config.controller_robot;
  /// the plant's truth is not the planner's). Throws std::invalid_argument
  /// on a setting the planner refuses.
  /// `lcm` (may be null): where each solve is published as plan_t.
  PlannerWorker(const LoopConfig& config, SpscRing<planner::MeasuredState>& states,
                SpscRing<planner::PlanMessage>& plans, lcm::LCM* lcm = nullptr);
  ~PlannerWorker();
  PlannerWorker(const PlannerWorker&) = delete;
  PlannerWorker& operator=(const PlannerWorker&) = delete;

  void start();
  /// Stops and joins the thread (idempotent).
  void stop();
  const PlannerReport& report() const noexcept { return report_; }  ///< after stop()

  /// New spheres (centres m at time `t_given` s of the run, radius m,
  /// velocity m/s), replacing the set; from any thread. Returns why they are
  /// refused (too many for the problem's slots, a radius <= 0, a value not
  /// finite), or nothing: taken at the next solve, each centre moved on from
  /// t_given along its velocity.
  std::optional<std::string> offer_obstacles(const std::vector<planner::SphereObstacle>& spheres, double t_given);

  /// Why `goal` (rad) cannot be planned to, from any thread: the arm there
  /// would be within planner.clearance_margin of a sphere of the newest set
  /// (configured or offered) that does not move, at time `t` s of the run
  /// (planner::goal_blocked_by). Nothing when it can.
  std::optional<std::string> goal_blocked(const JointVector& goal, double t);

 private:
  void run();
  void solve_from(const planner::MeasuredState& s);
  void take_news(const planner::MeasuredState& s);
  bool last_plan_collides(double t) const;
  void publish_plan(const planner::MeasuredState& s, const planner::SolveReport& r, const planner::Plan* plan,
                    double solve_ms);

  LoopConfig config_;
  SpscRing<planner::MeasuredState>& states_;
  SpscRing<planner::PlanMessage>& plans_;
  lcm::LCM* lcm_;
  std::unique_ptr<planner::GuidedPlanner> planner_;
  std::unique_ptr<ArmModel> model_;  // for plan_t's tool path
  JointVector goal_;                 // rad
  std::int64_t goal_generation_ = 0;
  bool spheres_unconfirmed_ = false;  // a sphere set came and no plan around it is accepted yet
  std::vector<planner::SphereObstacle> obstacles_;  // centres at t = 0 (GuidedPlanner's convention)
  std::mutex offered_mutex_;
  std::optional<std::vector<planner::SphereObstacle>> offered_;  // guarded by offered_mutex_; centres at t = 0
  std::vector<planner::SphereObstacle> newest_spheres_;  // guarded by offered_mutex_; the last set given, centres at t = 0
  std::unique_ptr<ArmModel> goal_model_;                  // guarded by offered_mutex_: goal_blocked()'s own
  long refused_in_row_ = 0;
  PlannerReport report_;
  std::unique_ptr<planner::PlanMessage> answer_;  // 17 kB: not on the thread's stack
  std::unique_ptr<planner::Plan> last_plan_;      // the last accepted (what the loop most likely follows)
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

/// The summary's "planner" object: the loop's side (states handed, plans
/// followed), the planner's (solves, refusals by reason, solve ms median,
/// p99, max), the guide, and the final distance to the goal (rad).
nlohmann::json planner_summary_json(const LoopConfig& config, const LoopResult& result, const PlannerReport& report);

}  // namespace rrr
