// bench_planner_scenarios: the NMPC planner in closed loop (rrr_model plan's
// run, tools/rrr_model/planned_move.hpp) on random obstacle scenarios, the
// constraint formulation against the seed author's penalty, each with and
// without the global guide (controller/planner/guide_path.hpp).
//
// A scenario is feasible by construction:
// - a start and a goal drawn in the middle 80 % of each joint's range (the
//   RRR: |q| <= 2.5 rad), at least 1 rad apart;
// - one to three spheres, each centred on the arm (a random point of a
//   random link, or the tool) at a random configuration of the straight
//   joint-space move between them, s in [0.3, 0.7]: the straight move
//   collides;
// - the start and the goal clear every sphere by 0.05 m or more;
// - a collision-free path exists: a witness is found by RRT-Connect with a
//   seed of its own (not the guide's) and 0.03 m clearance, or 0.02 m where
//   none is found at 0.03 m (GuideSettings' fallback). The witness
//   is the guide's own algorithm: a scenario it cannot solve in 20000
//   samples is never drawn, so the guide's success rate here is partly the
//   selection's.
// A draw that fails any of these is discarded and counted.
//
// Each run is checked on the executed motion, at every 1 ms tick, with
// core's forward kinematics (capsule_clearance.hpp): collided (clearance < 0),
// reached (max |q - goal| < 1e-3 rad at the end) without a collision, and,
// if not reached, moving at the last tick (max |qd| > 1e-3 rad/s: it
// oscillates, dithers or creeps; one tick does not say which) or at rest (a
// local minimum, or a planner whose solves were refused: that column says).
//
//   bench_planner_scenarios [--robot rrr|puma560|both] [--scenarios 100] [--duration 8] [--seed 1]
//                           [--json FILE] [--keep-paths K] [--scenarios-only]
// Prints progress on stderr, a table on stdout; --json writes every run, with
// the executed q and the frame origins (m) at 50 Hz for the first K
// scenarios of each arm (for plots: tools/plot_scenarios.py).
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <random>

#include "bench_common.hpp"
#include "core/arm_model.hpp"
#include "core/robot_description.hpp"
#include "planned_move.hpp"
#include "planner/capsule_clearance.hpp"
#include "planner/guide_path.hpp"
#include "planner/nmpc_planner.hpp"

namespace {

using rrr::JointVector;
using namespace rrr::planner;

struct Scenario {
  JointVector q0, goal;
  std::vector<SphereObstacle> spheres;
};

/// Draws from [0, 1) with the top 53 bits (no library-dependent distribution).
double uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

struct Generator {
  const rrr::RobotDescription& arm;
  const rrr::ArmModel& model;
  CollisionBodies bodies;
  std::mt19937_64 rng;
  int discarded = 0;
  // Discarded draws by reason.
  int too_close = 0, start_or_goal_near = 0, no_witness = 0;

  JointVector draw_configuration() {
    const int n = arm.dof();
    JointVector q(n);
    for (int j = 0; j < n; ++j) {
      const double lo = std::max(arm.joints[j].q_min, -2.5), hi = std::min(arm.joints[j].q_max, 2.5);
      const double mid = 0.5 * (lo + hi), half = 0.4 * (hi - lo);
      q[j] = mid - half + 2.0 * half * uniform(rng);
    }
    return q;
  }

  double clearance(const JointVector& q, const std::vector<SphereObstacle>& s) const {
    return min_clearance(model.frame_origins(q), bodies.segments, bodies.segment_radii, bodies.tool_radius, s);
  }

  Scenario next(int index) {
    const bool planar = arm.rrr_closed_form.has_value();
    for (;;) {
      Scenario sc;
      sc.q0 = draw_configuration();
      sc.goal = draw_configuration();
      if ((sc.goal - sc.q0).norm() < 1.0) {
        ++discarded;
        ++too_close;
        continue;
      }
      const int count = 1 + static_cast<int>(uniform(rng) * 3.0);
      for (int i = 0; i < count; ++i) {
        const double s = 0.3 + 0.4 * uniform(rng);
        const rrr::FrameOrigins f = model.frame_origins(sc.q0 + s * (sc.goal - sc.q0));
        const int body = static_cast<int>(uniform(rng) * static_cast<double>(bodies.segments.size() + 1));
        SphereObstacle o;
        if (body == static_cast<int>(bodies.segments.size())) {
          o.center = f.p[f.count - 1];
        } else {
          const auto [a, b] = bodies.segments[body];
          o.center = f.p[a] + uniform(rng) * (f.p[b] - f.p[a]);
        }
        if (planar) o.center.z() = 0.0;
        o.radius = planar ? 0.05 + 0.07 * uniform(rng) : 0.06 + 0.09 * uniform(rng);
        sc.spheres.push_back(o);
      }
      if (clearance(sc.q0, sc.spheres) < 0.05 || clearance(sc.goal, sc.spheres) < 0.05) {
        ++discarded;
        ++start_or_goal_near;
        continue;
      }
      GuideSettings witness;
      witness.clearance = 0.03;
      witness.seed = 1000003ULL + static_cast<std::uint64_t>(index) * 7919ULL + static_cast<std::uint64_t>(discarded);
      if (!plan_guide_path(arm, model, bodies, sc.spheres, sc.q0, sc.goal, witness).found) {
        ++discarded;
        ++no_witness;
        continue;
      }
      return sc;
    }
  }
};

struct Config {
  ObstacleMode mode;
  bool guide;
  std::string name() const { return std::string(to_string(mode)) + (guide ? " + guide" : ", no guide"); }
};

struct Tally {
  int runs = 0, reached_clear = 0, collided = 0, moving = 0, at_rest = 0, mostly_refused = 0, clipped = 0;
  double worst_clearance = INFINITY, longest_solve_ms = 0.0, total_s = 0.0;
};

nlohmann::json row(const JointVector& v) {
  nlohmann::json out = nlohmann::json::array();
  for (int i = 0; i < v.size(); ++i) out.push_back(v[i]);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The NMPC planner in closed loop on random obstacle scenarios: constraint against penalty, with and "
               "without the global guide"};
  std::string robot = "both", json_path;
  int scenarios = 100, keep_paths = 6;
  double duration = 8.0;
  std::uint64_t seed = 1;
  app.add_option("--robot", robot, "rrr, puma560 or both")->check(CLI::IsMember({"rrr", "puma560", "both"}));
  app.add_option("--scenarios", scenarios, "scenarios per arm")->check(CLI::Range(1, 100000));
  app.add_option("--duration", duration, "simulated time per run, s")->check(CLI::Range(0.1, 600.0));
  app.add_option("--seed", seed, "the scenarios' random seed");
  app.add_option("--json", json_path, "write every run here");
  app.add_option("--keep-paths", keep_paths, "scenarios per arm whose executed q goes into the JSON")
      ->check(CLI::Range(0, 100000));
  bool scenarios_only = false;
  app.add_flag("--scenarios-only", scenarios_only, "draw the scenarios and print what was discarded; run nothing");
  rrr::bench::parse_or_exit(app, argc, argv);

  const std::vector<Config> configs = {{ObstacleMode::kConstraint, true},
                                       {ObstacleMode::kPenalty, true},
                                       {ObstacleMode::kConstraint, false},
                                       {ObstacleMode::kPenalty, false}};
  nlohmann::json out = nlohmann::json::object();
  std::cout << "| arm | formulation | reached, no collision | collided | not reached, moving at the last tick |"
               " not reached, at rest | more than half the solves refused | clipped at a torque limit |"
               " worst clearance (m) | longest solve (ms) |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const std::string r : {"rrr", "puma560"}) {
    if (robot != "both" && robot != r) continue;
    const rrr::RobotDescription arm = r == "rrr" ? rrr::rrr_description() : rrr::puma560_description();
    const auto model = rrr::make_arm_model(arm);
    PlannerSettings base;
    base.max_obstacles = 3;
    const NmpcPlanner geometry(arm, base);  // the capsules the planner uses
    Generator gen{arm, *model, {geometry.segments(), geometry.segment_radii(), base.tool_radius},
                  std::mt19937_64(seed), 0};
    std::vector<Tally> tally(configs.size());
    nlohmann::json runs = nlohmann::json::array();
    const auto start = std::chrono::steady_clock::now();
    int spheres_of[4] = {0, 0, 0, 0};
    for (int i = 0; i < scenarios; ++i) {
      const Scenario sc = gen.next(i);
      ++spheres_of[sc.spheres.size()];
      if (scenarios_only) continue;
      nlohmann::json entry{{"q0", row(sc.q0)}, {"goal", row(sc.goal)}, {"spheres", nlohmann::json::array()}};
      for (const auto& s : sc.spheres)
        entry["spheres"].push_back({s.center.x(), s.center.y(), s.center.z(), s.radius});
      for (std::size_t c = 0; c < configs.size(); ++c) {
        rrr::tools::PlannedMove m;
        m.q0 = sc.q0;
        m.qd0 = JointVector::Zero(arm.dof());
        m.goal = sc.goal;
        m.obstacles = sc.spheres;
        m.settings = base;
        m.settings.obstacle_mode = configs[c].mode;
        m.guide = configs[c].guide;
        m.duration = duration;
        const auto t0 = std::chrono::steady_clock::now();
        const nlohmann::json res = rrr::tools::run_planned_move(arm, m);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        Tally& t = tally[c];
        ++t.runs;
        t.total_s += wall;
        const double clear = res["min_clearance"].get<double>();
        const bool reached = res["reached"].get<bool>(), collided = clear < 0.0;
        const bool moving = !reached && res["final_speed"].get<double>() > 1e-3;
        t.reached_clear += reached && !collided;
        t.collided += collided;
        t.moving += moving;
        t.at_rest += !reached && !moving;
        t.mostly_refused += 2 * res["failed_solves"].get<int>() > res["solves"].get<int>();
        t.clipped += res["saturated_ticks"].get<long>() > 0;
        t.worst_clearance = std::min(t.worst_clearance, clear);
        t.longest_solve_ms = std::max(t.longest_solve_ms, res["solve_ms"]["max"].get<double>());
        nlohmann::json run{{"config", configs[c].name()},
                           {"reached", reached},
                           {"min_clearance", clear},
                           {"final_error", res["final_error"]},
                           {"final_speed", res["final_speed"]},
                           {"failed_solves", res["failed_solves"]},
                           {"refused", res["refused"]},
                           {"solve_ms", res["solve_ms"]},
                           {"saturated_ticks", res["saturated_ticks"]},
                           {"guide_found", res["guide"].value("found", false)}};
        if (i < keep_paths) {
          // The executed q at 50 Hz, and the frame origins there (core's
          // forward kinematics), so that a plot computes no kinematics.
          nlohmann::json q = nlohmann::json::array(), origins = nlohmann::json::array();
          for (std::size_t k = 0; k < res["q"].size(); k += 20) {
            q.push_back(res["q"][k]);
            JointVector qk(arm.dof());
            for (int j = 0; j < arm.dof(); ++j) qk[j] = res["q"][k][j].get<double>();
            const rrr::FrameOrigins f = model->frame_origins(qk);
            nlohmann::json pts = nlohmann::json::array();
            for (int o = 0; o < f.count; ++o) pts.push_back({f.p[o].x(), f.p[o].y(), f.p[o].z()});
            origins.push_back(pts);
          }
          run["q_50hz"] = q;
          run["frame_origins_50hz"] = origins;
        }
        entry[configs[c].name()] = run;
        std::cerr << "[" << r << " " << i + 1 << "/" << scenarios << "] " << std::left << std::setw(22)
                  << configs[c].name() << (reached ? " reached" : (moving ? " moving " : " at rest")) << std::fixed
                  << std::setprecision(3) << "  clearance " << std::setw(7) << clear << " m"
                  << (collided ? "  COLLIDED" : "") << "  " << std::setprecision(1) << wall << " s\n";
      }
      runs.push_back(entry);
    }
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    for (std::size_t c = 0; c < configs.size() && !scenarios_only; ++c) {
      const Tally& t = tally[c];
      auto pct = [&](int v) {
        std::ostringstream s;
        s << v << " (" << std::fixed << std::setprecision(0) << 100.0 * v / t.runs << " %)";
        return s.str();
      };
      std::cout << "| " << r << " | " << configs[c].name() << " | " << pct(t.reached_clear) << " | "
                << pct(t.collided) << " | " << pct(t.moving) << " | " << pct(t.at_rest) << " | " << t.mostly_refused
                << " | " << t.clipped << " | " << std::fixed << std::setprecision(3) << t.worst_clearance << " | "
                << std::setprecision(0) << t.longest_solve_ms << " |\n";
    }
    std::cerr << r << ": " << scenarios << " scenarios (" << gen.discarded << " draws discarded: " << gen.too_close
              << " start and goal less than 1 rad apart, " << gen.start_or_goal_near
              << " start or goal within 0.05 m of a sphere, " << gen.no_witness << " no witness path), spheres "
              << spheres_of[1] << " x 1, " << spheres_of[2] << " x 2, " << spheres_of[3] << " x 3; " << std::fixed
              << std::setprecision(0) << elapsed << " s\n";
    nlohmann::json segments = nlohmann::json::array();
    for (const auto& [a, b] : geometry.segments()) segments.push_back({a, b});
    out[r] = {{"scenarios", runs},
              {"discarded_draws", gen.discarded},
              {"discarded", {{"start_goal_closer_than_1_rad", gen.too_close},
                             {"start_or_goal_within_0.05_m", gen.start_or_goal_near},
                             {"no_witness_path", gen.no_witness}}},
              {"duration_s", duration},
              {"seed", seed},
              {"segments", segments},
              {"segment_radii", geometry.segment_radii()},
              {"tool_radius", base.tool_radius}};
  }
  if (!json_path.empty()) std::ofstream(json_path) << out.dump() << "\n";
  return 0;
}
