#include "loop/summary.hpp"

#include "loop/parameter_truth.hpp"
#include "loop/parameters_json.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <utility>

namespace rrr {
namespace {

nlohmann::json vec(const JointVector& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

// pNN: the upper edge of the 2 % bin holding the percentile (an upper bound);
// pNN_bin: that bin, [lo, hi] us, the percentile's true precision.
nlohmann::json percentiles_us(const DurationHistogram& h) {
  nlohmann::json j = {{"count", h.count()}, {"mean", h.mean_ns() * 1e-3}, {"max", h.max_ns() * 1e-3}};
  for (const auto& [key, p] : {std::pair<const char*, double>{"p50", 50.0}, {"p99", 99.0}, {"p99_9", 99.9}}) {
    const DurationHistogram::Range r = h.percentile_range_ns(p);
    j[key] = r.hi * 1e-3;
    j[std::string(key) + "_bin"] = {r.lo * 1e-3, r.hi * 1e-3};
  }
  return j;
}

// A percentile as its bin's range, to the digits that tell the edges apart
// (the bins are 2 % wide: three significant digits of the upper edge), e.g.
// "58.5-59.6", "216-218", "5.25-5.36".
std::string bin_range(const nlohmann::json& bin) {
  const double lo = bin[0].get<double>(), hi = bin[1].get<double>();
  const int decimals = hi > 0 ? std::max(0, 2 - static_cast<int>(std::floor(std::log10(hi)))) : 2;
  char b[64];
  std::snprintf(b, sizeof b, "%.*f-%.*f", decimals, lo, decimals, hi);
  return b;
}

// One model of the arm as the summary states it: the RRR's parameters or a
// chain's options, and B for flexible joints. With flexible joints a chain's
// links leave out G^2 Jm ("motor_inertia" false): the motors are B.
nlohmann::json model_json(const LoopConfig& c, const RobotDescription& d, const ModelOptions& o, const JointVector& B) {
  nlohmann::json j;
  if (d.rrr_closed_form) {
    j = parameters_to_json(*d.rrr_closed_form);
  } else {
    j = {{"motor_inertia", o.motor_inertia && !c.plant_options.flexible},
         {"payload_kg", o.payload_kg},
         {"mass_scale", o.mass_scale},
         {"payload_com_m", vec(o.payload_com_m)}};
  }
  if (c.plant_options.flexible) j["flexible_motor_inertia"] = vec(B);
  return j;
}

// Every parameter in which two models of the same layout differ, by name
// ("m3", "payload_com_m[2]"), with both values.
nlohmann::json model_differences(const nlohmann::json& plant, const nlohmann::json& controller) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& [key, a] : plant.items()) {
    const nlohmann::json& b = controller.at(key);
    if (a.is_array()) {
      for (std::size_t i = 0; i < a.size(); ++i) {
        if (a[i] != b[i]) out.push_back({{"name", key + "[" + std::to_string(i) + "]"}, {"plant", a[i]}, {"controller", b[i]}});
      }
    } else if (a != b) {
      out.push_back({{"name", key}, {"plant", a}, {"controller", b}});
    }
  }
  return out;
}

}  // namespace

nlohmann::json summary_json(const LoopConfig& c, const LoopResult& r) {
  const double n = r.ticks > 0 ? static_cast<double>(r.ticks) : 1.0;
  nlohmann::json j;
  j["stop_reason"] = stop_reason_name(r.reason);
  j["fault"] = r.fault;
  j["mode"] = c.offline ? "offline" : "realtime";
  j["rate_hz"] = c.rate_hz;
  j["duration_s"] = c.duration_s;
  j["robot"] = c.robot.name;
  j["robot_source"] = c.robot.source;  // "built-in" or the file it was read from
  j["joints"] = c.dof();
  j["joint_names"] = nlohmann::json::array();
  for (const auto& joint : c.robot.joints) j["joint_names"].push_back(joint.name);
  j["integrator"] = integrator_method_name(c.integrator.method);
  j["controller"] = controller_type_name(c.controller);
  // The law's gains: kp (1/s^2) and kd (1/s) for computed torque and PD +
  // gravity (PD + gravity scales them by M^_ii(0)); lambda (1/s), k (N m)
  // and phi (rad/s) for sliding mode.
  if (c.controller == ControllerType::kSlidingMode) {
    j["controller_gains"] = {{"lambda", vec(c.sliding_mode.lambda)}, {"k", vec(c.sliding_mode.k)}, {"phi", vec(c.sliding_mode.phi)}};
  } else if (c.controller == ControllerType::kAdaptive) {
    j["controller_gains"] = {{"lambda", vec(c.adaptive.lambda)}, {"damping", vec(c.adaptive.damping)}};
    if (c.adaptive.gamma.empty()) j["controller_gains"]["gamma_relative"] = c.adaptive.gamma_relative;
    else j["controller_gains"]["gamma"] = c.adaptive.gamma;
  } else {
    j["controller_gains"] = {{"kp", vec(c.gains.kp)}, {"kd", vec(c.gains.kd)}};
  }
  if (c.friction_compensation) {
    // The controller's friction model (scale already applied), N m s/rad and N m.
    const auto& fc = *c.friction_compensation;
    j["friction_compensation"] = {{"velocity", compensation_velocity_name(fc.velocity)},
                                  {"scale", fc.scale},
                                  {"viscous", vec(fc.model.viscous)},
                                  {"coulomb_positive", vec(fc.model.coulomb_positive)},
                                  {"coulomb_negative", vec(fc.model.coulomb_negative)},
                                  {"smooth_velocity", fc.model.smooth_velocity}};
  }
  if (r.observer.active) {
    // The momentum observer's residual r, N m: RMS over the ticks, max |r|, last.
    JointVector rms = r.observer.r_sq_sum;
    for (int i = 0; i < rms.size(); ++i) rms[i] = r.ticks > 0 ? std::sqrt(rms[i] / static_cast<double>(r.ticks)) : 0.0;
    j["observer"] = {{"gain", vec(c.observer_gain)},
                     {"feedforward", c.disturbance_feedforward},
                     {"rms_nm", vec(rms)},
                     {"max_nm", vec(r.observer.r_max)},
                     {"final_nm", vec(r.observer.r_final)}};
  }
  j["ticks"] = r.ticks;
  j["ticks_planned"] = c.ticks();
  j["simulated_s"] = r.sim_s;
  j["wall_s"] = r.wall_s;
  j["real_time_factor"] = r.wall_s > 0 ? r.sim_s / r.wall_s : 0.0;
  j["overruns"] = r.overruns;
  j["max_consecutive_overruns"] = r.max_consecutive_overruns;
  j["wake_latency_us"] = percentiles_us(r.wake_latency);
  j["compute_us"] = percentiles_us(r.compute);
  j["plant_us"] = percentiles_us(r.plant);
  j["law_us"] = percentiles_us(r.law);  // controller.type's compute() alone, with loop.profile_plant
  j["loop_own_us"] = percentiles_us(r.loop_own);  // compute_us less plant_us, tick by tick, with loop.profile_plant
  j["tracking_error_rad"] = {{"rms", vec((r.err_sq_sum / n).cwiseSqrt())},
                             {"max", vec(r.err_max)},
                             {"final", vec(r.final_error)}};
  j["peak_torque_nm"] = vec(r.peak_torque);
  j["torque_total_variation_nm"] = vec(r.torque_variation);  // sum_k |tau_k - tau_(k-1)| per joint
  j["torque_limit_nm"] = vec(c.limits.tau_max);
  // The simulated arm and the controller's model of it, and where they differ
  // (the controller's is the nominal model unless controller.model says otherwise).
  j["plant_parameters"] = model_json(c, c.robot, c.plant_model_options, c.plant_options.joints.motor_inertia);
  j["controller_model"] = model_json(c, c.controller_robot, c.controller_model_options, c.controller_B());
  j["model_differences"] = model_differences(j["plant_parameters"], j["controller_model"]);
  j["notes"] = c.notes;
  if (r.adaptation.active) {
    // theta^ at the start and the end, and the plant's true theta where it
    // is the target the estimate converges to (plant_parameter_truth);
    // otherwise null, and why.
    const auto controller_model = c.controller_arm_model();
    const int p = controller_model->parameter_count();
    const ParameterTruth truth_of_plant = plant_parameter_truth(c);
    const std::string& not_comparable = truth_of_plant.not_comparable;
    const bool comparable = not_comparable.empty();
    const ParameterVector& truth = truth_of_plant.theta;
    nlohmann::json params = nlohmann::json::array();
    for (int k = 0; k < p; ++k) {
      params.push_back({{"name", controller_model->parameter_name(k)},
                        {"initial", r.adaptation.initial[k]},
                        {"final", r.adaptation.final[k]},
                        {"plant", comparable ? nlohmann::json(truth[k]) : nlohmann::json()}});
    }
    j["adaptation"] = {{"projection_ticks", r.adaptation.projection_ticks},
                       {"projected_constraints", r.adaptation.projected_constraints},
                       {"start_projections", r.adaptation.start_projections},
                       {"adapted_parameters", r.adaptation.adapted},
                       {"samples_dropped", r.parameters_dropped},
                       {"parameters", params}};
    if (!comparable) j["adaptation"]["plant_values"] = "not shown: " + not_comparable;
  }
  // What made the plant realistic, so a study's table can name each run's conditions.
  const PlantOptions& po = c.plant_options;
  nlohmann::json realism = {{"friction", friction_model_name(po.friction.model)},
                            {"friction_events", r.friction_events},
                            {"flexible", po.flexible},
                            {"sensing_ideal", c.sensing.ideal()},
                            {"counts_per_rev", c.sensing.counts_per_rev},
                            {"noise_std_rad", c.sensing.noise_std},
                            {"seed", c.sensing.seed},
                            {"velocity", c.sensing.velocity == VelocitySource::kTrue ? "true" : "backward_difference"},
                            {"torque_delay_ticks", c.torque_delay_ticks},
                            {"composite_gain", vec(c.motor_velocity_gain)}};
  if (po.flexible) {
    realism["stiffness"] = vec(po.joints.stiffness);
    realism["damping"] = vec(po.joints.damping);
    realism["motor_inertia"] = vec(po.joints.motor_inertia);
  }
  j["plant_realism"] = realism;
  j["saturation"] = {{"joint_ticks", r.saturation_count}, {"ticks", r.saturated_ticks}};
  j["integrator_cost"] = {{"steps_per_tick", static_cast<double>(r.steps) / n},
                          {"rhs_evals_per_tick", static_cast<double>(r.rhs_evals) / n},
                          {"max_steps_tick", r.max_steps_tick},
                          {"max_rhs_evals_tick", r.max_rhs_tick}};
  j["telemetry_dropped"] = r.telemetry_dropped;
  j["events_dropped"] = r.events_dropped;
  j["safe_stop"] = r.safe_stop;
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  j["peak_rss_mib"] = static_cast<double>(ru.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
  j["final_state"] = {{"q", vec(r.final_state.q)}, {"qd", vec(r.final_state.qd)}};
  if (r.final_state.theta.size() != 0) {
    j["final_state"]["theta"] = vec(r.final_state.theta);
    j["final_state"]["thetad"] = vec(r.final_state.thetad);
  }
  j["final_torque_nm"] = vec(r.final_torque);
  return j;
}

std::string summary_text(const nlohmann::json& j) {
  char buf[2048];
  std::ostringstream os;
  // One number per joint, in `f` (a printf format for one double), spaced.
  auto joints = [](const nlohmann::json& a, const char* f) {
    std::string out;
    for (const auto& v : a) {
      char b[40];
      std::snprintf(b, sizeof b, f, v.get<double>());
      out += (out.empty() ? "" : " ") + std::string(b);
    }
    return out;
  };
  std::snprintf(buf, sizeof buf,
                "rrr_control summary (%s, %s, %s, %s, %.0f Hz)\n"
                "  stop               %s%s%s\n"
                "  ticks              %lld of %lld (%.3f s simulated, %.3f s wall, real-time factor %.1f)\n"
                "  overruns           %lld (max %lld consecutive)\n",
                j.value("robot", std::string("rrr")).c_str(), j["mode"].get<std::string>().c_str(),
                j["controller"].get<std::string>().c_str(),
                j["integrator"].get<std::string>().c_str(), j["rate_hz"].get<double>(),
                j["stop_reason"].get<std::string>().c_str(), j["fault"].get<std::string>().empty() ? "" : ": ",
                j["fault"].get<std::string>().c_str(), j["ticks"].get<long long>(), j["ticks_planned"].get<long long>(),
                j["simulated_s"].get<double>(), j["wall_s"].get<double>(), j["real_time_factor"].get<double>(),
                j["overruns"].get<long long>(), j["max_consecutive_overruns"].get<long long>());
  os << buf;
  if (j.contains("joint_names")) {
    // Which arm, from where, and its joints in order (the CSV's and telemetry's joint 1..N).
    std::string names;
    for (const auto& name : j["joint_names"]) names += (names.empty() ? "" : " ") + name.get<std::string>();
    os << "  robot              " << j.value("robot", std::string("?")) << " (" << j.value("robot_source", std::string("?"))
       << "), " << j["joint_names"].size() << " joints: " << names << "\n";
  }
  if (j.contains("controller_gains")) {
    // The law and its gains, one group per key (e.g. "lambda 20 20 20 1/s").
    static const std::pair<const char*, const char*> kUnits[] = {
        {"kp", "1/s^2"}, {"kd", "1/s"}, {"lambda", "1/s"}, {"k", "N m"}, {"phi", "rad/s"}, {"damping", "N m s/rad"}};
    std::string gains;
    for (auto [key, unit] : kUnits) {
      if (!j["controller_gains"].contains(key)) continue;
      gains += (gains.empty() ? "" : ", ") + std::string(key) + " " + joints(j["controller_gains"][key], "%g") + " " + unit;
    }
    if (j["controller_gains"].contains("gamma_relative")) {
      gains += ", gamma " + j["controller_gains"]["gamma_relative"].dump() + " theta_k(0)^2";
    }
    if (j["controller_gains"].contains("gamma")) {
      const auto& g = j["controller_gains"]["gamma"];
      gains += ", gamma " + (g.size() == 1 ? g[0].dump() : std::to_string(g.size()) + " entries");
    }
    os << "  controller gains   " << j["controller"].get<std::string>() << ": " << gains << "\n";
  }
  if (j.contains("observer")) {
    const auto& o = j["observer"];
    os << "  observer r         rms " << joints(o["rms_nm"], "%.3g") << " N m, max " << joints(o["max_nm"], "%.3g")
       << " N m (K_O " << joints(o["gain"], "%g") << " 1/s; "
       << (o["feedforward"].get<bool>() ? "fed forward: tau = tau_law - r" : "estimated only") << ")\n";
  }
  if (j.contains("friction_compensation")) {
    const auto& f = j["friction_compensation"];
    os << "  friction feed-fwd  at the " << f["velocity"].get<std::string>() << " velocity, scale "
       << f["scale"].dump() << ": b " << joints(f["viscous"], "%.3g") << " N m s/rad, c+ "
       << joints(f["coulomb_positive"], "%.3g") << " N m, c- " << joints(f["coulomb_negative"], "%.3g")
       << " N m, v_eps " << f["smooth_velocity"].dump() << " rad/s\n";
  }
  if (j.contains("adaptation")) {
    // The projection is never silent; then the largest relative moves of theta^.
    const auto& a = j["adaptation"];
    os << "  adaptation         " << a["adapted_parameters"].get<int>() << " of " << a["parameters"].size()
       << " parameters adapted (Gamma_k > 0); projection acted on " << a["projection_ticks"].get<long long>()
       << " ticks (" << a["projected_constraints"].get<long long>() << " constraints), "
       << a["start_projections"].get<int>() << " at the start (the nominal's own)\n";
    if (a.contains("plant_values")) os << "    plant values " << a["plant_values"].get<std::string>() << "\n";
    // The moved estimates, at most 12 lines (a 7-joint chain has 84): the rest are in the JSON.
    int shown = 0, moved = 0;
    for (const auto& e : a["parameters"]) {
      const double i0 = e["initial"].get<double>(), f = e["final"].get<double>();
      if (i0 == f) continue;
      if (++moved > 12) continue;
      ++shown;
      std::snprintf(buf, sizeof buf, "    %-40s %.6g -> %.6g", e["name"].get<std::string>().c_str(), i0, f);
      os << buf;
      if (!e["plant"].is_null()) {
        std::snprintf(buf, sizeof buf, "  (plant %.6g)", e["plant"].get<double>());
        os << buf;
      }
      os << "\n";
    }
    if (moved > shown) os << "    ... " << moved - shown << " more moved (the summary JSON's adaptation.parameters)\n";
  }
  if (j.contains("plant_parameters") && j.contains("controller_model")) {
    // Both models, then each parameter in which they differ.
    auto model = [](const nlohmann::json& m) {
      std::string out;
      for (const auto& [key, v] : m.items()) out += (out.empty() ? "" : ", ") + key + " " + v.dump();
      return out;
    };
    os << "  plant model        " << model(j["plant_parameters"]) << "\n";
    os << "  controller model   " << model(j["controller_model"]) << "\n";
    std::string diff;
    for (const auto& d : j.value("model_differences", nlohmann::json::array())) {
      diff += (diff.empty() ? "" : ", ") + d["name"].get<std::string>() + " (plant " + d["plant"].dump() +
              ", controller " + d["controller"].dump() + ")";
    }
    os << "  model differences  " << (diff.empty() ? "none in the rigid-body parameters (what the controller does not model is on the plant line)" : diff) << "\n";
  }
  if (j.contains("planner")) {
    // What the planner thread did, and where the arm ended against its goal.
    const auto& p = j["planner"];
    char first_plan[48] = "";
    if (p["first_plan_s"].get<double>() >= 0) {
      std::snprintf(first_plan, sizeof first_plan, ", the first at %.3f s", p["first_plan_s"].get<double>());
    }
    std::snprintf(buf, sizeof buf,
                  "  planner            %s obstacles (%ld), %s, %.0f Hz: %ld solves, %ld accepted, %ld refused (max %ld "
                  "in a row); %ld plans followed%s%s\n"
                  "  planner solve      median %.2f  p99 %.2f  max %.2f ms\n"
                  "%s",
                  p["obstacle_mode"].get<std::string>().c_str(), p["obstacles"].get<long>(),
                  p["solve_mode"].get<std::string>().c_str(), p["rate_hz"].get<double>(), p["solves"].get<long>(),
                  p["accepted"].get<long>(), p["refused"].get<long>(), p["max_refused_in_row"].get<long>(),
                  p["plans_followed"].get<long>(), first_plan,
                  p["follow"].get<bool>() ? "" : " (shadow mode: the trajectory moves the arm)",
                  p["solve_ms"]["median"].get<double>(), p["solve_ms"]["p99"].get<double>(),
                  p["solve_ms"]["max"].get<double>(), "");
    os << buf;
    if (p["reached"].is_null()) {
      os << "  planner goal       not the run's: "
         << (p["follow"].get<bool>() ? "a command took the arm from the planner at tick " +
                                           std::to_string(p["released_tick"].get<long long>())
                                     : std::string("shadow mode, the trajectory moved the arm"))
         << "\n";
    } else {
      std::snprintf(buf, sizeof buf, "  planner goal       %s: final error %.3e rad\n",
                    p["reached"].get<bool>() ? "reached" : "NOT reached", p["goal_error_rad"].get<double>());
      os << buf;
    }
    for (const auto& [status, count] : p["refused_by_status"].items()) {
      os << "    refused " << count.get<long>() << "x: " << status << "\n";
    }
    if (!p["held"].get<std::string>().empty()) os << "  planner held       " << p["held"].get<std::string>() << "\n";
    if (p.value("goals_applied", 0L) > 0 || p.value("obstacle_sets_taken", 0L) > 0) {
      os << "  planner over LCM   " << p["goals_applied"].get<long>() << " new goals applied, "
         << p["obstacle_sets_taken"].get<long>() << " sphere sets taken, " << p["guide"]["plans"].get<long>()
         << " guide searches, " << p["cold_starts"].get<long>() << " cold restarts, " << p["old_goal_plans"].get<long>()
         << " plans for a replaced goal not followed\n";
    }
    if (p["guide"]["used"].get<bool>()) {
      os << "  planner guide      " << (p["guide"]["found"].get<bool>() ? "found" : "NOT found") << ": "
         << p["guide"]["status"].get<std::string>() << "\n";
    }
    const long lost = p["states_dropped"].get<long>() + p["answers_dropped"].get<long>() + p["stale_plans"].get<long>();
    if (lost > 0 || p["states_skipped"].get<long>() > 0 || p["late_answers"].get<long>() > 0) {
      os << "  planner behind     " << p["late_answers"].get<long>() << " answers a planner period late, "
         << p["states_skipped"].get<long>() << " states skipped, " << p["states_dropped"].get<long>()
         << " states and " << p["answers_dropped"].get<long>() << " answers dropped, "
         << p["stale_plans"].get<long>() << " plans over before they arrived\n";
    }
  }
  for (const auto& note : j.value("notes", nlohmann::json::array())) os << "  note               " << note.get<std::string>() << "\n";
  if (j.contains("plant_realism")) {
    // One line of what is not ideal about the plant, if anything.
    const auto& pr = j["plant_realism"];
    std::string what;
    auto add = [&](const std::string& s) { what += (what.empty() ? "" : ", ") + s; };
    if (pr["friction"] != "none") {
      add(pr["friction"].get<std::string>() + " friction (" + std::to_string(pr["friction_events"].get<long long>()) +
          " events)");
    }
    if (pr["flexible"].get<bool>()) add(pr["composite_gain"].empty() ? "flexible joints" : "flexible joints, composite law");
    if (pr["counts_per_rev"].get<long long>() > 0) add(std::to_string(pr["counts_per_rev"].get<long long>()) + " counts/rev encoders");
    if (pr["noise_std_rad"].get<double>() > 0) add("sensor noise");
    if (pr["velocity"] != "true") add("estimated velocity");
    if (pr["torque_delay_ticks"].get<int>() > 0) add("torque one tick late");
    if (!what.empty()) os << "  plant              " << what << "\n";
  }
  for (const char* key : {"wake_latency_us", "compute_us"}) {
    const auto& h = j[key];
    // Percentiles as the 2 % bin holding them; the maximum is exact.
    std::snprintf(buf, sizeof buf, "  %-18s p50 %s  p99 %s  p99.9 %s  max %.2f us (percentiles: their 2 %% bin)\n",
                  std::string(key).substr(0, std::string(key).size() - 3).c_str(), bin_range(h["p50_bin"]).c_str(),
                  bin_range(h["p99_bin"]).c_str(), bin_range(h["p99_9_bin"]).c_str(), h["max"].get<double>());
    os << buf;
  }
  os << "  tracking error rms " << joints(j["tracking_error_rad"]["rms"], "%.3e") << " rad\n";
  os << "  tracking error max " << joints(j["tracking_error_rad"]["max"], "%.3e") << " rad\n";
  os << "  final error        " << joints(j["tracking_error_rad"]["final"], "%.3e") << " rad\n";
  os << "  peak torque        " << joints(j["peak_torque_nm"], "%.3f") << " N m  (limits "
     << joints(j["torque_limit_nm"], "%.1f") << ")\n";
  if (j.contains("torque_total_variation_nm")) {
    os << "  torque variation   " << joints(j["torque_total_variation_nm"], "%.4g") << " N m (sum of |tau_k - tau_k-1|)\n";
  }
  std::snprintf(buf, sizeof buf,
                "  saturation         %lld joint-ticks\n"
                "  integrator         %.2f steps, %.2f RHS evaluations per tick (max %lld, %lld)\n"
                "  telemetry dropped  %lld samples, %lld events\n"
                "  peak memory        %.1f MiB resident\n",
                j["saturation"]["joint_ticks"].get<long long>(), j["integrator_cost"]["steps_per_tick"].get<double>(),
                j["integrator_cost"]["rhs_evals_per_tick"].get<double>(),
                j["integrator_cost"]["max_steps_tick"].get<long long>(),
                j["integrator_cost"]["max_rhs_evals_tick"].get<long long>(), j["telemetry_dropped"].get<long long>(),
                j["events_dropped"].get<long long>(), j["peak_rss_mib"].get<double>());
  os << buf;
  if (j.contains("link")) {  // arm.kind "lcm": the wire as the controller saw it, and the robot's own count
    const nlohmann::json& l = j["link"];
    std::snprintf(buf, sizeof buf,
                  "  link               latency p50 %.1f  p99 %.1f  max %.1f us; %lld states answered, %lld gaps, "
                  "%lld duplicates, %lld stale, %lld missed, %lld late\n"
                  "  robot's count      %lld missed, %lld late, %lld rejected, %lld timeouts, %lld late trips\n",
                  l["latency_us"]["p50"].get<double>(), l["latency_us"]["p99"].get<double>(),
                  l["latency_us"]["max"].get<double>(), l["answered"].get<long long>(), l["gaps"].get<long long>(),
                  l["duplicates"].get<long long>(), l["stale"].get<long long>(), l["missed"].get<long long>(),
                  l["late"].get<long long>(), l["robot"]["missed"].get<long long>(), l["robot"]["late"].get<long long>(),
                  l["robot"]["rejected"].get<long long>(), l["robot"]["timeouts"].get<long long>(),
                  l["robot"]["late_trips"].get<long long>());
    os << buf;
  }
  return os.str();
}

}  // namespace rrr
