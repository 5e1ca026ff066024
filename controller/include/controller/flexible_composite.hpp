#pragma once
/// \file flexible_composite.hpp
/// Composite control of flexible joints (singular perturbation, Spong 1987):
/// the rigid law for the slow motion plus a fast correction that damps the
/// joints' oscillation,
///
///   tau = tau_rigid(desired, q, qd) - Kf (thetad - qd)
///
/// tau_rigid is a rigid controller designed on the rigid limit of the arm
/// (M + B: MotorInertiaArm); Kf (N m s/rad per joint) acts on the measured
/// rate across the spring, which is zero in the rigid limit, so the slow
/// design is untouched. With Kf = 0 this is the rigid law alone, which
/// mismatches the plant. Real-time safe.

#include <memory>

#include "controller/controller.hpp"

namespace rrr {

class FlexibleCompositeController final : public Controller {
 public:
  /// `rigid`: the slow law (owned). `kf`: Kf, one entry per joint, >= 0.
  FlexibleCompositeController(std::unique_ptr<Controller> rigid, const JointVector& kf)
      : rigid_(std::move(rigid)), kf_(kf) {}

  /// `measured` must carry theta and thetad (flexible joints).
  JointVector compute(const DesiredState& d, const PlantState& measured) noexcept override {
    return rigid_->compute(d, measured) - kf_.cwiseProduct(measured.thetad - measured.qd);
  }
  const char* name() const noexcept override { return "flexible_composite"; }

 private:
  std::unique_ptr<Controller> rigid_;
  JointVector kf_;
};

}  // namespace rrr
