#pragma once
// The turn about the world vertical since a start, from the gyro alone: the body's attitude
// relative to the start is integrated (exact rotation per tick), and the heading change is the
// angle between the body's forward axis then and now, both projected on the start's horizontal
// plane. Integrating ω·up instead is not a heading once the trunk turns over (a flip passes
// through vertical): that integral drifts by tens of degrees over a backflip.
#include <Eigen/Geometry>
#include <cmath>

namespace set {

class HeadingMeter {
 public:
  // gravity: the unit vector pointing down, in the body frame at the start.
  void reset(const Eigen::Vector3d& gravity) {
    attitude_.setIdentity();
    up_ = -gravity.normalized();
  }
  // omega: body-frame angular velocity (rad/s), held for dt seconds.
  void update(const Eigen::Vector3d& omega, double dt) {
    const double angle = omega.norm() * dt;
    if (!(angle > 0)) return;
    attitude_ = (attitude_ * Eigen::Quaterniond(Eigen::AngleAxisd(angle, omega / omega.norm()))).normalized();
  }
  // Signed heading change (rad, counter-clockwise seen from above) since reset().
  double change() const {
    const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
    const Eigen::Vector3d before = x - up_ * up_.x();
    Eigen::Vector3d now = attitude_ * x;
    now -= up_ * up_.dot(now);
    return std::atan2(up_.dot(before.cross(now)), before.dot(now));
  }

 private:
  Eigen::Quaterniond attitude_ = Eigen::Quaterniond::Identity();  // body now → body at the start
  Eigen::Vector3d up_ = Eigen::Vector3d::UnitZ();                 // world vertical, start body frame
};

}  // namespace set
