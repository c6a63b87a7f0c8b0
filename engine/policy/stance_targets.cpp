#include "engine/policy/stance_targets.h"

#include "estimator/kinematics.h"

namespace set {

void set_leg_pd(JointTargets& t, int leg, const Eigen::Vector3d& q, const Eigen::Vector3d& qd,
                const std::array<double, 3>& kp, const std::array<double, 3>& kd) {
  for (int j = 0; j < 3; ++j) {
    t.q[3 * leg + j] = q[j];
    t.qd[3 * leg + j] = qd[j];
    t.tau_ff[3 * leg + j] = 0;
    t.kp[3 * leg + j] = kp[j];
    t.kd[3 * leg + j] = kd[j];
  }
}

JointTargets stance_targets(const BalanceController& balance, const RobotView& view, const BodyTarget& target,
                            const std::array<bool, kNumLegs>& stance,
                            const std::array<Eigen::Vector3d, kNumLegs>& held_feet,
                            const std::array<double, 3>& stance_kd, const std::array<double, 3>& kp,
                            const std::array<double, 3>& kd) {
  const auto tau = BalanceController::joint_torques(view, balance.foot_forces(view, target, stance));
  JointTargets t;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (stance[leg]) {
      const Eigen::Matrix3d J = foot_jacobian(leg, view.q[leg]);
      const Eigen::Vector3d rate =
          J.fullPivLu().solve(Eigen::Vector3d(-view.velocity - view.omega.cross(view.foot[leg])));
      for (int j = 0; j < 3; ++j) {
        t.q[3 * leg + j] = view.q[leg][j];
        t.qd[3 * leg + j] = rate[j];
        t.kd[3 * leg + j] = stance_kd[j];
        t.tau_ff[3 * leg + j] = tau[3 * leg + j];
      }
    } else {
      set_leg_pd(t, leg, leg_inverse_kinematics(leg, held_feet[leg]), Eigen::Vector3d::Zero(), kp, kd);
    }
  }
  return t;
}

}  // namespace set
