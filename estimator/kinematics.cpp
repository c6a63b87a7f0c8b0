#include "estimator/kinematics.h"

namespace set {

namespace {
Eigen::Matrix3d rot_x(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix();
}
Eigen::Matrix3d rot_y(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix();
}
}  // namespace

LegKinematics leg_kinematics(int leg, const std::array<double, 3>& q) {
  const double sx = (leg == 0 || leg == 1) ? 1.0 : -1.0;  // front legs at +x
  const double sy = (leg == 1 || leg == 3) ? 1.0 : -1.0;  // left legs at +y
  const Eigen::Vector3d abad_origin(sx * 0.164, sy * 0.042, 0.0);
  const Eigen::Vector3d hip_offset(0.0, sy * 0.094, 0.0), knee_offset(0.0, 0.0, -0.12), foot_offset(0.0055, 0.0, -0.17391);
  const Eigen::Matrix3d Ra = rot_x(q[0]), Rh = rot_y(q[1]), Rk = rot_y(q[2]);
  const Eigen::Vector3d shank = Rk * foot_offset;     // knee -> foot, in the thigh frame
  const Eigen::Vector3d u = knee_offset + shank;      // hip joint -> foot, thigh frame
  const Eigen::Vector3d w = hip_offset + Rh * u;      // abad -> foot, abad frame
  LegKinematics k;
  k.foot = abad_origin + Ra * w;
  const Eigen::Vector3d ex = Eigen::Vector3d::UnitX(), ey = Eigen::Vector3d::UnitY();
  k.jacobian.col(0) = ex.cross(Ra * w);               // abad: rotation about the trunk's x
  k.jacobian.col(1) = Ra * ey.cross(Rh * u);          // hip: about the abad frame's y
  k.jacobian.col(2) = Ra * Rh * ey.cross(shank);      // knee: about the thigh frame's y
  return k;
}

}  // namespace set
