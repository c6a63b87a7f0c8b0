#include "engine/robot/robot.h"

#include <mutex>
#include <stdexcept>
#include <string>

namespace set {

ModelPtr load_model(const std::filesystem::path& file) {
  static std::mutex parser;  // MuJoCo's XML loader is not safe to call from two threads at once
  std::lock_guard<std::mutex> lock(parser);
  char error[1000] = "";
  mjModel* m = mj_loadXML(file.c_str(), nullptr, error, sizeof(error));
  if (!m) throw std::runtime_error("cannot load model " + file.string() + ": " + error);
  return ModelPtr(m);
}

namespace {
int require(const mjModel* m, int type, const std::string& name) {
  int id = mj_name2id(m, type, name.c_str());
  if (id < 0) throw std::runtime_error("robot model lacks '" + name + "'");
  return id;
}
}  // namespace

RobotIndex index_robot(const mjModel* m) {
  RobotIndex ix;
  ix.trunk_body = require(m, mjOBJ_BODY, "trunk");
  ix.floor_geom = require(m, mjOBJ_GEOM, "floor");
  ix.imu_site = require(m, mjOBJ_SITE, "imu");
  ix.gyro_adr = m->sensor_adr[require(m, mjOBJ_SENSOR, "imu_gyro")];
  ix.accel_adr = m->sensor_adr[require(m, mjOBJ_SENSOR, "imu_accel")];
  for (int leg = 0; leg < kNumLegs; ++leg) {
    std::string l = kLegNames[leg];
    ix.foot_site[leg] = require(m, mjOBJ_SITE, l + "_foot");
    ix.foot_geom[leg] = require(m, mjOBJ_GEOM, l + "_foot");
    for (int j = 0; j < 3; ++j) {
      std::string name = l + "_" + kJointNames[j];
      int joint = require(m, mjOBJ_JOINT, name);
      int k = 3 * leg + j;
      ix.qpos_adr[k] = m->jnt_qposadr[joint];
      ix.dof_adr[k] = m->jnt_dofadr[joint];
      ix.actuator[k] = require(m, mjOBJ_ACTUATOR, name);
      ix.q_lo[k] = m->jnt_range[2 * joint];
      ix.q_hi[k] = m->jnt_range[2 * joint + 1];
    }
  }
  return ix;
}

std::array<double, kNumJoints> stand_joint_pose(const RobotConfig& robot) {
  std::array<double, kNumJoints> q{};
  for (int k = 0; k < kNumJoints; ++k) q[k] = robot.stand_pose[k % 3];
  return q;
}

}  // namespace set
