#pragma once
// The simulated robot: owns its mjModel copy (randomized at reset) and mjData, steps physics
// with the actuator model at physics rate, and produces o, the IMU extension and the truth o'.
#include <array>
#include <cstdint>
#include <vector>

#include "engine/robot/actuator.h"
#include "engine/robot/config.h"
#include "engine/robot/perturbation.h"
#include "engine/robot/randomization.h"
#include "engine/robot/robot.h"
#include "engine/robot/sensors.h"

namespace set {

enum class InitialPose { Stand, Side, Back };

struct StepStatus {
  bool diverged = false;  // the state blew up: the robot was put back at rest, the clock kept going
};

// A Sim's whole mid-episode state, for checkpoints (RL training resumes episodes bit-identically):
// the episode seed (the domain is redrawn from it), MuJoCo's integration state (time, qpos, qvel,
// act, ctrl, applied forces, the solver's warm start) and the sensor model's noise stream and biases.
// qpos is the one the last mj_step1 received (it renormalizes the free joint's quaternion in place,
// and renormalizing a restored qpos again could move its last bit).
// Pushes are not part of it (restore refuses a Sim with pushes pending).
struct SimState {
  uint64_t seed = 0;
  InitialPose pose = InitialPose::Stand;
  double time = 0;
  std::vector<double> qpos, qvel, act, ctrl, qacc_warmstart, qfrc_applied, xfrc_applied;
  SensorModel::State sensors;
  std::array<double, kNumJoints> torques{};
  int divergences = 0;
};

class Sim {
 public:
  explicit Sim(const EngineConfig& config);

  // New episode: draws the domain from seed, puts the robot in pose on the ground at rest.
  void reset(uint64_t seed, InitialPose pose = InitialPose::Stand);
  // One policy tick: physics_per_policy physics steps, PD and limits at each step.
  StepStatus step(const JointTargets& targets);

  Observation observe() { return sensors_.observe(data_.get()); }  // cmd entries zero
  Privileged truth() const { return true_privileged(model_.get(), data_.get(), index_.trunk_body); }
  // IMU samples since the last clear_imu (the episode clears it at every estimator tick).
  const ImuExtension& imu() const { return imu_; }
  void clear_imu() { imu_.count = 0; }

  // save_state() then, on any Sim of the same config, restore(state) continues exactly as this one
  // would. restore throws std::invalid_argument on arrays of the wrong size, std::logic_error when
  // pushes are pending at save.
  SimState save_state() const;
  void restore(const SimState& state);

  void push(const Push& p) { pushes_.push_back(p); }
  // N·s still to be delivered by the pushes not yet over (|force| × time left of each).
  double pending_push_impulse() const;
  std::array<bool, kNumLegs> foot_contacts() const;  // truth, for metrics only
  bool trunk_touches_floor() const;                  // a geom of the trunk body (not a leg) on the floor; metrics only
  // Any robot geom but the four feet on the floor: the trunk, the head, an abad, a thigh, a calf or
  // a knee; what a person sees as the body touching down. A calf contact within kFootEndRadius of
  // its foot's centre is the foot's (the calf box ends beside the foot sphere: such contacts come
  // with every step). Metrics only.
  bool non_foot_touches_floor() const { return non_foot_floor_geom() >= 0; }
  int non_foot_floor_geom() const;  // the first such geom on the floor, -1 where there is none
  static constexpr double kFootEndRadius = 0.03;  // m

  double time() const { return data_->time; }
  uint64_t seed() const { return seed_; }
  int divergences() const { return divergences_; }
  double total_mass() const;
  double stand_height() const { return stand_height_; }  // h*_walk: trunk-CoM z at the stand pose
  const DomainSample& domain() const { return domain_; }
  const RobotIndex& index() const { return index_; }
  const EngineConfig& config() const { return config_; }
  const std::array<double, kNumJoints>& last_torques() const { return torques_; }
  // Read-only views for the renderer's copy, the truth estimator and tests. Never for the policy.
  const mjModel* model() const { return model_.get(); }
  const mjData* data() const { return data_.get(); }
  mjModel* mutable_model_for_tests() { return model_.get(); }

 private:
  void place(InitialPose pose);
  void apply_pushes();
  bool state_is_bad() const;
  StepStatus diverge();  // counts it and resets the robot, keeping the time

  EngineConfig config_;
  ModelPtr base_model_, model_;
  DataPtr data_;
  RobotIndex index_;
  SensorModel sensors_;
  DomainSample domain_;
  ImuExtension imu_;
  std::vector<Push> pushes_;
  std::array<double, kNumJoints> torques_{};
  std::vector<double> qpos_integrated_;  // qpos before the last mj_step1 / mj_forward (for save_state)
  uint64_t seed_ = 0;
  InitialPose pose_ = InitialPose::Stand;
  int divergences_ = 0;
  double stand_height_ = 0;
  int warnings_seen_ = 0;
};

}  // namespace set
