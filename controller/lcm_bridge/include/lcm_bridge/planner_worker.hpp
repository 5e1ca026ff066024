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
///   report: solves, accepted, refused by reason, refused in a row, solve
///           times (ms), the guide, and why the run held (if it did)
///
/// Real time: when it falls behind, it solves from the newest state only
/// (the older ones are counted as skipped and get no answer). Offline:
/// every state, in order, each answered, so a run is deterministic. Never
/// on the loop's thread: building the problem and each solve allocate. A
/// solve that throws is a refusal with the exception's text.

#include <atomic>
#include <map>
#include <memory>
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
  planner::GuidePath guide;
};

class PlannerWorker {
 public:
  /// Builds the NMPC for the controller's model (config.controller_robot;
  /// the plant's truth is not the planner's). Throws std::invalid_argument
  /// on a setting the planner refuses.
  PlannerWorker(const LoopConfig& config, SpscRing<planner::MeasuredState>& states,
                SpscRing<planner::PlanMessage>& plans);
  ~PlannerWorker();
  PlannerWorker(const PlannerWorker&) = delete;
  PlannerWorker& operator=(const PlannerWorker&) = delete;

  void start();
  /// Stops and joins the thread (idempotent).
  void stop();
  const PlannerReport& report() const noexcept { return report_; }  ///< after stop()

 private:
  void run();
  void solve_from(const planner::MeasuredState& s);

  LoopConfig config_;
  SpscRing<planner::MeasuredState>& states_;
  SpscRing<planner::PlanMessage>& plans_;
  std::unique_ptr<planner::GuidedPlanner> planner_;
  long refused_in_row_ = 0;
  PlannerReport report_;
  std::unique_ptr<planner::PlanMessage> answer_;  // 17 kB: not on the thread's stack
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

/// The summary's "planner" object: the loop's side (states handed, plans
/// followed), the planner's (solves, refusals by reason, solve ms median,
/// p99, max), the guide, and the final distance to the goal (rad).
nlohmann::json planner_summary_json(const LoopConfig& config, const LoopResult& result, const PlannerReport& report);

}  // namespace rrr
