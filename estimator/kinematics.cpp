#include "estimator/kinematics.h"

#include <algorithm>
#include <cmath>

namespace set {

namespace {
using G = LegGeometry;
double side(int leg) { return (leg == 0 || leg == 2) ? -1.0 : 1.0; }  // right legs at −y
double front(int leg) { return leg < 2 ? 1.0 : -1.0; }
const double kCalfLength = std::hypot(G::kFootX, G::kFootZ);
const double kCalfAngle = std::atan2(G::kFootX, -G::kFootZ);  // δ: the foot sits slightly forward
Eigen::Matrix3d rot_x(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix(); }
Eigen::Matrix3d rot_y(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix(); }
}  // namespace

Eigen::Vector3d hip_position(int leg) { return {front(leg) * G::kHipX, side(leg) * G::kHipY, 0.0}; }

Eigen::Vector3d foot_position(int leg, const Eigen::Vector3d& q) {
  const double c1 = std::cos(q[1]), s1 = std::sin(q[1]), c12 = std::cos(q[1] + q[2]), s12 = std::sin(q[1] + q[2]);
  // Planar (x, z) in the abad frame: thigh then calf, each rotated about y.
  const double x = -G::kThigh * s1 + c12 * G::kFootX + s12 * G::kFootZ;
  const double z = -G::kThigh * c1 - s12 * G::kFootX + c12 * G::kFootZ;
  const double y = side(leg) * G::kAbadToHip;
  const double c0 = std::cos(q[0]), s0 = std::sin(q[0]);
  return hip_position(leg) + Eigen::Vector3d(x, c0 * y - s0 * z, s0 * y + c0 * z);
}

Eigen::Matrix3d foot_jacobian(int leg, const Eigen::Vector3d& q) {
  const double c0 = std::cos(q[0]), s0 = std::sin(q[0]), c1 = std::cos(q[1]), s1 = std::sin(q[1]);
  const double c12 = std::cos(q[1] + q[2]), s12 = std::sin(q[1] + q[2]);
  const double y = side(leg) * G::kAbadToHip;
  const double z = -G::kThigh * c1 - s12 * G::kFootX + c12 * G::kFootZ;
  // Planar partials.
  const double dx_dq2 = -s12 * G::kFootX + c12 * G::kFootZ, dz_dq2 = -c12 * G::kFootX - s12 * G::kFootZ;
  const double dx_dq1 = -G::kThigh * c1 + dx_dq2, dz_dq1 = G::kThigh * s1 + dz_dq2;
  Eigen::Matrix3d J;
  J << 0, dx_dq1, dx_dq2,                        //
      -s0 * y - c0 * z, -s0 * dz_dq1, -s0 * dz_dq2,  //
      c0 * y - s0 * z, c0 * dz_dq1, c0 * dz_dq2;
  return J;
}

LegKinematics leg_kinematics(int leg, const std::array<double, 3>& q) {
  const Eigen::Vector3d hip_offset(0.0, side(leg) * G::kAbadToHip, 0.0), knee_offset(0.0, 0.0, -G::kThigh);
  const Eigen::Vector3d foot_offset(G::kFootX, 0.0, G::kFootZ);
  const Eigen::Matrix3d Ra = rot_x(q[0]), Rh = rot_y(q[1]), Rk = rot_y(q[2]);
  const Eigen::Vector3d shank = Rk * foot_offset;  // knee -> foot, in the thigh frame
  const Eigen::Vector3d u = knee_offset + shank;   // hip joint -> foot, thigh frame
  const Eigen::Vector3d w = hip_offset + Rh * u;   // abad -> foot, abad frame
  LegKinematics k;
  k.foot = hip_position(leg) + Ra * w;
  const Eigen::Vector3d ex = Eigen::Vector3d::UnitX(), ey = Eigen::Vector3d::UnitY();
  k.jacobian.col(0) = ex.cross(Ra * w);           // abad: rotation about the trunk's x
  k.jacobian.col(1) = Ra * ey.cross(Rh * u);      // hip: about the abad frame's y
  k.jacobian.col(2) = Ra * Rh * ey.cross(shank);  // knee: about the thigh frame's y
  return k;
}

Eigen::Vector3d leg_inverse_kinematics(int leg, const Eigen::Vector3d& foot) {
  const Eigen::Vector3d d = foot - hip_position(leg);
  const double y = side(leg) * G::kAbadToHip;
  // Abad: in the y–z plane the foot lies at distance sqrt(y² + z²) with the planar z below.
  const double r2 = d[1] * d[1] + d[2] * d[2];
  const double z = -std::sqrt(std::max(r2 - y * y, 1e-6));
  const double q0 = std::atan2(d[2], d[1]) - std::atan2(z, y);
  // Knee from the planar distance (law of cosines), bent backwards.
  const double min_reach = std::abs(G::kThigh - kCalfLength) + 1e-3, max_reach = G::kThigh + kCalfLength - 1e-4;
  double reach = std::clamp(std::hypot(d[0], z), min_reach, max_reach);
  double cos_knee = (reach * reach - G::kThigh * G::kThigh - kCalfLength * kCalfLength) / (2 * G::kThigh * kCalfLength);
  const double q2 = kCalfAngle - std::acos(std::clamp(cos_knee, -1.0, 1.0));
  // Hip: rotate the thigh-frame foot onto the target direction in the x–z plane.
  const double s2 = std::sin(q2), c2 = std::cos(q2);
  const double fx = c2 * G::kFootX + s2 * G::kFootZ, fz = -G::kThigh - s2 * G::kFootX + c2 * G::kFootZ;
  const double q1 = std::atan2(-d[0], -z) - std::atan2(-fx, -fz);
  return {std::remainder(q0, 2 * M_PI), std::remainder(q1, 2 * M_PI), q2};
}

}  // namespace set
