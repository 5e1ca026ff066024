#pragma once
// Test helper: a planner thread stand-in that speaks the loop's planner
// protocol (planner/plan_exchange.hpp) without CasADi: it answers each
// measured state with a plan of constant velocity v (rad/s) on joint 1 from
// that state's q, or with a refusal, as its policy says; or stays silent.
// Its answers are in closed form, so the tests check the loop against them.
#include <atomic>
#include <functional>
#include <thread>

#include "loop/spsc_ring.hpp"
#include "planner/plan_exchange.hpp"

namespace rrr::test {

class PlannerStub {
 public:
  /// kOldGoal: a plan labelled with the goal before the state's (a solve for a replaced goal).
  /// kRefuseHold: refused, with hold_now (the last plan would hit spheres that came since).
  enum class Answer { kPlan, kRefuse, kStalePlan, kSilent, kOldGoal, kRefuseHold };
  /// policy(i): how to answer the i-th state (i = 0, 1, ...).
  PlannerStub(SpscRing<planner::MeasuredState>& states, SpscRing<planner::PlanMessage>& plans, double v,
              std::function<Answer(int)> policy)
      : states_(states), plans_(plans), v_(v), policy_(std::move(policy)) {
    thread_ = std::thread([this] { run(); });
  }
  ~PlannerStub() {
    stop_.store(true);
    thread_.join();
  }
  int answered() const { return answered_.load(); }
  /// The goal the last state carried (read after the run), rad, and its generation.
  std::int64_t last_goal_generation() const { return last_goal_generation_.load(); }
  double last_goal(int j) const { return last_goal_[j]; }
  int resumed_states() const { return resumed_seen_.load(); }  ///< states marked MeasuredState::resumed

  /// The stub's plan from state (t0, q0): q_1(t) = q0_1 + v (t - t0), the other joints held; 20 intervals of 50 ms.
  static planner::Plan constant_velocity(const planner::MeasuredState& s, double v) {
    planner::Plan p;
    p.dof = s.dof;
    p.horizon = 20;
    p.dt = 0.05;
    p.t0 = s.t;
    for (int k = 0; k <= p.horizon; ++k) {
      for (int j = 0; j < s.dof; ++j) {
        p.q(j, k) = s.q[j] + (j == 0 ? v * k * p.dt : 0.0);
        p.qd(j, k) = j == 0 ? v : 0.0;
        p.qdd(j, k) = 0.0;
      }
    }
    return p;
  }

 private:
  void run() {
    planner::MeasuredState s;
    int i = 0;
    while (!stop_.load()) {
      if (!states_.try_pop(s)) {
        std::this_thread::yield();
        continue;
      }
      const Answer a = policy_(i++);
      if (a == Answer::kSilent) continue;
      m_.answers_tick = s.tick;
      m_.goal_generation = a == Answer::kOldGoal ? s.goal_generation - 1 : s.goal_generation;
      last_goal_generation_.store(s.goal_generation);
      for (int j = 0; j < s.dof; ++j) last_goal_[j] = s.goal[j];
      m_.accepted = a != Answer::kRefuse && a != Answer::kRefuseHold;
      m_.hold_now = a == Answer::kRefuseHold;
      resumed_seen_.fetch_add(s.resumed ? 1 : 0);
      if (m_.accepted) {
        m_.plan = constant_velocity(s, v_);
        if (a == Answer::kStalePlan) m_.plan.t0 = s.t - 2.0;  // ended 1 s before it arrives
      }
      while (!plans_.try_push(m_) && !stop_.load()) std::this_thread::yield();
      answered_.fetch_add(1);
    }
  }
  SpscRing<planner::MeasuredState>& states_;
  SpscRing<planner::PlanMessage>& plans_;
  double v_;
  std::function<Answer(int)> policy_;
  planner::PlanMessage m_;
  std::atomic<bool> stop_{false};
  std::atomic<int> answered_{0};
  std::atomic<std::int64_t> last_goal_generation_{-1};
  std::atomic<int> resumed_seen_{0};
  double last_goal_[kMaxJoints] = {};
  std::thread thread_;
};

}  // namespace rrr::test
