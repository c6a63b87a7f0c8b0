#pragma once
// What the robot is: the compiled MuJoCo model and every index looked up by name once.
#include <array>
#include <filesystem>
#include <memory>

#include <mujoco/mujoco.h>

#include "engine/robot/config.h"
#include "estimator/types.h"

namespace set {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// Loads an MJCF file; throws std::runtime_error with MuJoCo's message on failure.
ModelPtr load_model(const std::filesystem::path& file);

struct RobotIndex {
  int trunk_body = -1;
  int floor_geom = -1;
  int imu_site = -1;
  int gyro_adr = -1, accel_adr = -1;             // into sensordata
  std::array<int, kNumLegs> foot_site{};
  std::array<int, kNumLegs> foot_geom{};
  std::array<int, kNumJoints> qpos_adr{}, dof_adr{}, actuator{};
  std::array<double, kNumJoints> q_lo{}, q_hi{};  // joint ranges
};

// Looks up every name the code relies on (the trunk, the floor, the imu site and its sensors, the
// feet, the joints and their motors); throws naming the first one missing.
RobotIndex index_robot(const mjModel* m);

constexpr const char* kLegNames[kNumLegs] = {"FR", "FL", "RR", "RL"};
constexpr const char* kJointNames[3] = {"abad", "hip", "knee"};

// Joint angles of the stand pose for all 12 joints.
std::array<double, kNumJoints> stand_joint_pose(const RobotConfig& robot);

}  // namespace set
