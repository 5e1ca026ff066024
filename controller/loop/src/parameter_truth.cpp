#include "loop/parameter_truth.hpp"

namespace rrr {

ParameterTruth plant_parameter_truth(const LoopConfig& c) {
  const auto controller_model = c.controller_arm_model();
  const auto plant_model = c.plant_model();
  const int p = controller_model->parameter_count();
  ParameterTruth out;
  std::string& why = out.not_comparable;
  if (plant_model->parameter_count() != p) why = "the plant's model has another parameter set";
  for (int k = 0; why.empty() && k < p; ++k) {
    if (std::string(plant_model->parameter_name(k)) != controller_model->parameter_name(k)) {
      why = "the plant's model has another parameter set";
    }
  }
  if (why.empty() && c.plant_options.flexible) {
    why = "elastic joints: the controller's theta holds the motors' inertia G^2 Jm, the plant's rigid model does not";
  }
  if (why.empty() && c.plant_options.friction.model != FrictionModel::kNone) {
    why = "plant friction is not in the plant's model parameters";
  }
  if (why.empty() && c.robot.rrr_closed_form && c.controller_robot.rrr_closed_form &&
      (c.robot.rrr_closed_form->L2 != c.controller_robot.rrr_closed_form->L2 ||
       c.robot.rrr_closed_form->g != c.controller_robot.rrr_closed_form->g)) {
    why = "L2 or g differ: the controller's Y takes its own as known";
  }
  out.theta = why.empty() ? plant_model->dynamic_parameters() : ParameterVector();
  return out;
}

}  // namespace rrr
