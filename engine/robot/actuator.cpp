#include "engine/robot/actuator.h"

#include <algorithm>
#include <cmath>

namespace set {

double limit_torque(double tau, double qd, const RobotConfig& robot) {
  double limit = robot.torque_limit;
  if (tau * qd > 0) {  // motoring
    double speed = std::abs(qd);
    if (speed >= robot.speed_zero_torque) {
      limit = 0;
    } else if (speed > robot.speed_full_torque) {
      limit *= (robot.speed_zero_torque - speed) / (robot.speed_zero_torque - robot.speed_full_torque);
    }
  }
  return std::clamp(tau, -limit, limit);
}

void compute_torques(const JointTargets& t, const double* q, const double* qd, const RobotConfig& robot,
                     double strength, double kp_scale, double kd_scale, double* tau_out) {
  for (int k = 0; k < kNumJoints; ++k) {
    double tau = t.kp[k] * kp_scale * (t.q[k] - q[k]) + t.kd[k] * kd_scale * (t.qd[k] - qd[k]) + t.tau_ff[k];
    tau_out[k] = limit_torque(strength * tau, qd[k], robot);
  }
}

}  // namespace set
