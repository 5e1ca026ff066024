#pragma once
/// \file parameter_truth.hpp
/// The plant's true theta, where it is what the adaptive law's theta^
/// converges to: the controller's regressor parameters evaluated on the
/// plant's model. The summary and the parameter telemetry state the same one.

#include <string>

#include "core/arm_model.hpp"
#include "loop/loop_config.hpp"

namespace rrr {

struct ParameterTruth {
  /// theta of the plant, the controller model's order and units
  /// (ArmModel::parameter_name); empty when not comparable.
  ParameterVector theta;
  /// "" when theta is given, else why the plant has no such theta.
  std::string not_comparable;
};

/// Comparable when the plant's model has the same parameter set (same
/// names), nothing in the plant lies outside its rigid-body model (elastic
/// joints, whose motor inertia G^2 Jm the controller folds into theta;
/// friction, whose viscous part is not the model's B), and for the RRR the
/// two share L2 and g, which the closed-form Y takes as known. Start-up only
/// (allocates).
ParameterTruth plant_parameter_truth(const LoopConfig& c);

}  // namespace rrr
