#pragma once
// The walking task for PPO on the real simulator (the paper's first stage, §V-A): a Sim
// stepped at the env's own rates (default physics 200 Hz, policy 50 Hz, legged_gym's dt 0.005 and
// decimation 4), its actuator model, sensor noise and domain randomization as configured.
//
//   action   and observations: the policy's interface, engine/policy/walk_policy_io.h (the same
//            rule the deployed policy follows); in training o' is the simulator's truth.
//   commands drawn uniformly from the command box at reset and every resample_seconds (a draw
//            from the interval), zero with probability zero_probability (standing still). With the
//            curriculum on, each env draws from the box scaled by its own level (about 0): it starts
//            at curriculum_start and rises by curriculum_step after an episode that ran its full
//            length with a mean tracking_lin_vel term of at least curriculum_threshold (legged_gym's
//            command curriculum), up to 1 (the whole box).
//   reward   a weighted sum of named terms (walk_reward_names()), each scale multiplied by the
//            policy dt as legged_gym does; the terms read the simulator's truth (the reward is
//            not the policy). With only_positive_rewards the step's sum is clipped at 0 from below.
//   pushes   when configured, a random horizontal shove every few seconds (see the config).
//   done     trunk tilt beyond max_tilt, the trunk touching the ground, the trunk CoM below
//            min_height, or the simulator diverging; truncated at episode_seconds.
//
// Checkpoints: save_state() serializes the Sim's integration state (SimState: qpos, qvel, act,
// ctrl, warm start, time, sensor noise stream, with the domain redrawn from the episode seed) plus
// the env's command state, Rng, previous action and velocities, feet air times and observation
// history, so load_state() continues bit-identically (tests/lab/walk_env_test.cpp checks it).
#include <array>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/random.h"
#include "engine/policy/walk_policy_io.h"
#include "engine/robot/sim.h"
#include "rl/vec_env.h"

namespace set {

class ConfigReader;

// The reward terms, in the order the config lists them.
const std::vector<std::string>& walk_reward_names();

struct WalkEnvConfig {
  WalkPolicyIo io;  // observations, history, last action, action scale and clip, PD gains

  int physics_hz = 200, policy_hz = 50;
  double episode_seconds = 20.0;
  bool sensor_noise = true;     // configs/sensors.json as it is, or off
  bool randomization = true;    // configs/randomization.json as it is, or off

  // The command box (Policy I, engine/policy/command.h CommandRange): vx in [lo, hi], vy and yaw
  // rate symmetric.
  std::array<double, 2> vx{-1.0, 2.0}, vy{-0.6, 0.6}, yaw_rate{-2.0, 2.0};
  std::array<double, 2> resample_seconds{5.0, 10.0};
  double zero_probability = 0.1;
  bool curriculum = true;
  double curriculum_start = 0.3, curriculum_step = 0.1, curriculum_threshold = 0.8;

  // Pushes (legged_gym's push_robots, as a force rather than a velocity edit): with pushes on, every
  // push_interval seconds (a draw from the interval) the whole robot gets a horizontal velocity
  // change, uniform in +-push_velocity (world x, y; m/s), from a force on the trunk over one policy
  // step. The config's "pushes" section; without it, none.
  bool pushes = false;
  std::array<double, 2> push_interval{5.0, 10.0}, push_velocity{1.0, 0.6};

  double max_tilt_degrees = 70.0;  // trunk z axis from vertical
  double min_height = 0.12;        // m, trunk CoM
  bool terminate_on_trunk_contact = true;

  // Rewards: scale per term (walk_reward_names(); 0 switches one off) and the terms' parameters.
  std::vector<double> reward_scales;  // one per walk_reward_names()
  double tracking_sigma = 0.25;
  double base_height_target = 0.25;   // m
  double feet_air_time_target = 0.25;  // s (legged_gym's 0.5 is ANYmal's)
  bool only_positive_rewards = true;

  int obs_dim() const { return io.input_dim(); }
  double policy_dt() const { return 1.0 / policy_hz; }
  int episode_steps() const;
  double scale(const std::string& reward) const;  // throws std::invalid_argument for an unknown name
  nlohmann::json to_json() const;
};

// The scales of configs/training/rl_walk.json (legged_gym's where it has the term; see its _comment).
WalkEnvConfig default_walk_env_config();
// Every key required; unknown keys and reward names are errors (ConfigError naming file and key).
WalkEnvConfig read_walk_env_config(ConfigReader& reader);

// What one step measured, for the rewards and the curve (truth).
struct WalkStepInfo {
  std::array<double, 3> command{};       // vx, vy, yaw rate
  std::array<double, 3> lin_vel{};       // trunk CoM velocity, trunk frame
  std::array<double, 3> ang_vel{};       // trunk frame
  std::array<double, 3> gravity{};       // projected gravity, trunk frame
  double height = 0;                     // trunk CoM z
  std::array<double, kNumJoints> torques{}, joint_acc{}, action{}, last_action{};
  std::array<bool, kNumLegs> first_contact{};
  std::array<double, kNumLegs> air_time_at_contact{};
  int collisions = 0;  // leg contacts with the ground other than feet (a calf touching within 3 cm of its
                       // foot sphere counts as the foot)
  bool trunk_contact = false;
  bool terminated = false;
};

// The unweighted value of the named term for a step.
double walk_reward_term(const std::string& name, const WalkStepInfo& info, const WalkEnvConfig& config);

class WalkEnv : public Environment {
 public:
  // engine: the robot, sensor and randomization configs (their sim rates are replaced by the env's).
  WalkEnv(const EngineConfig& engine, const WalkEnvConfig& config);

  int obs_dim() const override { return config_.obs_dim(); }
  int act_dim() const override { return kNumJoints; }
  void reset(uint64_t seed, std::span<float> obs) override;
  StepOutcome step(std::span<const float> action, std::span<float> obs) override;
  nlohmann::json save_state() const override;
  void load_state(const nlohmann::json& state) override;
  std::string name() const override { return "walk env"; }

  // For tests and tools.
  void set_command(const std::array<double, 3>& command) { command_ = command; }
  const std::array<double, 3>& command() const { return command_; }
  const WalkStepInfo& last_info() const { return info_; }
  const Sim& sim() const { return sim_; }
  int steps() const { return steps_; }
  double command_scale() const { return level_; }  // the curriculum's level (1 without it)
  // The per-term reward sums (scaled, before clipping) and tracking errors since the last take.
  struct Tally {
    long long steps = 0;
    double vx_sq = 0, vy_sq = 0, yaw_sq = 0;  // squared tracking errors, summed
    std::vector<double> terms;                // per walk_reward_names()
  };
  Tally take_tally();

 private:
  void write_obs(std::span<float> obs);
  void draw_command();
  void schedule_push();
  void push_if_due();

  WalkEnvConfig config_;
  Sim sim_;
  int episode_steps_;
  std::array<double, kNumJoints> stand_{};
  uint64_t seed_ = 0;
  Rng rng_;
  std::array<double, 3> command_{};
  int steps_ = 0, next_resample_ = 0;
  WalkPolicyInput input_;
  std::array<double, kNumJoints> last_qd_{};
  std::array<double, kNumLegs> air_time_{};
  std::array<bool, kNumLegs> last_contact_{};
  WalkStepInfo info_;
  Tally tally_;
  Rng push_rng_;                 // its own stream: pushes leave the commands' draws as they were
  int next_push_ = 0;            // step of the next push
  double level_ = 1;             // carried across episodes (the curriculum)
  double episode_tracking_ = 0;  // sum of the tracking_lin_vel term this episode
};

}  // namespace set
