#include "engine/lab/rl/walk_env.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/config_reader.h"
#include "engine/robot/perturbation.h"
#include "estimator/io/format_error.h"

namespace set {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kFootZone = 0.03;  // m beyond the foot sphere's radius

double square(double x) { return x * x; }

}  // namespace

const std::vector<std::string>& walk_reward_names() {
  static const std::vector<std::string> names = {
      "tracking_lin_vel", "tracking_ang_vel", "lin_vel_z",   "ang_vel_xy", "orientation", "base_height",
      "torques",          "dof_acc",          "action_rate", "feet_air_time", "collision", "termination"};
  return names;
}

int WalkEnvConfig::episode_steps() const { return static_cast<int>(std::lround(episode_seconds * policy_hz)); }

double WalkEnvConfig::scale(const std::string& reward) const {
  const auto& names = walk_reward_names();
  const auto it = std::find(names.begin(), names.end(), reward);
  if (it == names.end()) throw std::invalid_argument("unknown reward term '" + reward + "'");
  return reward_scales.at(static_cast<size_t>(it - names.begin()));
}

nlohmann::json WalkEnvConfig::to_json() const {
  nlohmann::json scales = nlohmann::json::object();
  for (size_t i = 0; i < walk_reward_names().size(); ++i) scales[walk_reward_names()[i]] = reward_scales.at(i);
  nlohmann::json j = {{"physics_hz", physics_hz},
                      {"policy_hz", policy_hz},
                      {"episode_seconds", episode_seconds},
                      {"sensor_noise", sensor_noise},
                      {"randomization", randomization},
                      {"commands",
                       {{"vx", vx},
                        {"vy", vy},
                        {"yaw_rate", yaw_rate},
                        {"resample_seconds", resample_seconds},
                        {"zero_probability", zero_probability},
                        {"curriculum", curriculum},
                        {"curriculum_start", curriculum_start},
                        {"curriculum_step", curriculum_step},
                        {"curriculum_threshold", curriculum_threshold}}},
                      {"termination",
                       {{"max_tilt_degrees", max_tilt_degrees},
                        {"min_height", min_height},
                        {"trunk_contact", terminate_on_trunk_contact}}},
                      {"rewards",
                       {{"scales", scales},
                        {"tracking_sigma", tracking_sigma},
                        {"base_height_target", base_height_target},
                        {"feet_air_time_target", feet_air_time_target},
                        {"only_positive_rewards", only_positive_rewards}}}};
  if (pushes) j["pushes"] = {{"interval_seconds", push_interval}, {"velocity", push_velocity}};
  write_walk_policy_io(io, j);
  return j;
}

WalkEnvConfig default_walk_env_config() {
  WalkEnvConfig c;
  // tracking_lin_vel .. termination, as walk_reward_names().
  c.reward_scales = {1.0, 0.5, -2.0, -0.05, -1.0, -10.0, -2e-4, -2.5e-7, -0.01, 1.0, -1.0, 0.0};
  return c;
}

WalkEnvConfig read_walk_env_config(ConfigReader& r) {
  WalkEnvConfig c = default_walk_env_config();
  c.io = read_walk_policy_io(r);
  r.read("physics_hz", c.physics_hz, 100, 10000);
  r.read("policy_hz", c.policy_hz, 1, 1000);
  if (c.physics_hz % c.policy_hz != 0) r.fail("policy_hz", "must divide physics_hz");
  r.read("episode_seconds", c.episode_seconds, 0.01, 3600.0);
  r.read("sensor_noise", c.sensor_noise);
  r.read("randomization", c.randomization);
  r.read_section("commands", c, [](ConfigReader& s, WalkEnvConfig& c) {
    c.vx = s.interval("vx", -10, 10);
    c.vy = s.interval("vy", -10, 10);
    c.yaw_rate = s.interval("yaw_rate", -20, 20);
    c.resample_seconds = s.interval("resample_seconds", 0.02, 3600);
    s.read("zero_probability", c.zero_probability, 0.0, 1.0);
    s.read("curriculum", c.curriculum);
    s.read("curriculum_start", c.curriculum_start, 0.0, 1.0);
    s.read("curriculum_step", c.curriculum_step, 0.0, 1.0);
    s.read("curriculum_threshold", c.curriculum_threshold, 0.0, 1.0);
  });
  if (r.has("pushes")) {
    c.pushes = true;
    r.read_section("pushes", c, [](ConfigReader& s, WalkEnvConfig& c) {
      c.push_interval = s.interval("interval_seconds", 0.02, 3600);
      c.push_velocity = s.numbers<2>("velocity", 0.0, 10.0);
    });
  }
  r.read_section("termination", c, [](ConfigReader& s, WalkEnvConfig& c) {
    s.read("max_tilt_degrees", c.max_tilt_degrees, 1.0, 180.0);
    s.read("min_height", c.min_height, 0.0, 1.0);
    s.read("trunk_contact", c.terminate_on_trunk_contact);
  });
  r.read_section("rewards", c, [](ConfigReader& s, WalkEnvConfig& c) {
    s.read_section("scales", c, [](ConfigReader& t, WalkEnvConfig& c) {
      for (size_t i = 0; i < walk_reward_names().size(); ++i)
        t.read(walk_reward_names()[i], c.reward_scales[i], -1e6, 1e6);
    });
    s.read("tracking_sigma", c.tracking_sigma, 1e-4, 100.0);
    s.read("base_height_target", c.base_height_target, 0.0, 1.0);
    s.read("feet_air_time_target", c.feet_air_time_target, 0.0, 10.0);
    s.read("only_positive_rewards", c.only_positive_rewards);
  });
  return c;
}

// Each term as legged_gym writes it (legged_robot.py, _reward_*), on the trunk-frame truth.
double walk_reward_term(const std::string& name, const WalkStepInfo& s, const WalkEnvConfig& c) {
  if (name == "tracking_lin_vel")
    return std::exp(-(square(s.command[0] - s.lin_vel[0]) + square(s.command[1] - s.lin_vel[1])) / c.tracking_sigma);
  if (name == "tracking_ang_vel") return std::exp(-square(s.command[2] - s.ang_vel[2]) / c.tracking_sigma);
  if (name == "lin_vel_z") return square(s.lin_vel[2]);
  if (name == "ang_vel_xy") return square(s.ang_vel[0]) + square(s.ang_vel[1]);
  if (name == "orientation") return square(s.gravity[0]) + square(s.gravity[1]);
  if (name == "base_height") return square(s.height - c.base_height_target);
  auto sum_sq = [](const std::array<double, kNumJoints>& a) {
    double t = 0;
    for (double x : a) t += x * x;
    return t;
  };
  if (name == "torques") return sum_sq(s.torques);
  if (name == "dof_acc") return sum_sq(s.joint_acc);
  if (name == "action_rate") {
    double t = 0;
    for (int k = 0; k < kNumJoints; ++k) t += square(s.action[k] - s.last_action[k]);
    return t;
  }
  if (name == "feet_air_time") {  // rewards long steps at touchdown, only when asked to move
    if (std::hypot(s.command[0], s.command[1]) <= 0.1) return 0.0;
    double t = 0;
    for (int leg = 0; leg < kNumLegs; ++leg)
      if (s.first_contact[leg]) t += s.air_time_at_contact[leg] - c.feet_air_time_target;
    return t;
  }
  if (name == "collision") return s.collisions;
  if (name == "termination") return s.terminated ? 1.0 : 0.0;
  throw std::invalid_argument("unknown reward term '" + name + "'");
}

namespace {

EngineConfig env_engine(const EngineConfig& engine, const WalkEnvConfig& c) {
  EngineConfig e = engine;
  e.sim.physics_hz = c.physics_hz;
  e.sim.policy_hz = c.policy_hz;
  e.sim.estimator_hz = c.policy_hz;
  if (!c.sensor_noise) e.sensors.enabled = false;
  if (!c.randomization) e.randomization.enabled = false;
  return e;
}

}  // namespace

WalkEnv::WalkEnv(const EngineConfig& engine, const WalkEnvConfig& config)
    : config_(config),
      sim_(env_engine(engine, config)),
      episode_steps_(config.episode_steps()),
      stand_(stand_joint_pose(engine.robot)),
      input_(config.io),
      level_(config.curriculum ? config.curriculum_start : 1.0) {
  if (config_.reward_scales.size() != walk_reward_names().size())
    throw std::invalid_argument("WalkEnv: expected " + std::to_string(walk_reward_names().size()) + " reward scales");
  tally_.terms.assign(walk_reward_names().size(), 0.0);
}

void WalkEnv::draw_command() {
  if (rng_.uniform() < config_.zero_probability) {
    command_ = {0, 0, 0};
  } else {
    const double k = level_;
    command_ = {rng_.uniform(k * config_.vx[0], k * config_.vx[1]), rng_.uniform(k * config_.vy[0], k * config_.vy[1]),
                rng_.uniform(k * config_.yaw_rate[0], k * config_.yaw_rate[1])};
  }
  const double hold = rng_.uniform(config_.resample_seconds[0], config_.resample_seconds[1]);
  next_resample_ = steps_ + std::max(1, static_cast<int>(std::lround(hold * config_.policy_hz)));
}

void WalkEnv::schedule_push() {
  if (!config_.pushes) return;
  const double wait = push_rng_.uniform(config_.push_interval[0], config_.push_interval[1]);
  next_push_ = steps_ + std::max(1, static_cast<int>(std::lround(wait * config_.policy_hz)));
}

void WalkEnv::push_if_due() {
  if (!config_.pushes || steps_ < next_push_) return;
  const double h = sim_.model()->opt.timestep;
  const int substeps = config_.physics_hz / config_.policy_hz;
  const std::array<double, 3> dv{push_rng_.uniform(-config_.push_velocity[0], config_.push_velocity[0]),
                                 push_rng_.uniform(-config_.push_velocity[1], config_.push_velocity[1]), 0.0};
  // Applied at each substep of this policy step (the duration ends half a substep before the next
  // step), so its impulse is the force times substeps * h.
  Push p = push_for_velocity_change(dv, sim_.total_mass(), sim_.time(), substeps * h);
  p.duration = (substeps - 0.5) * h;
  sim_.push(p);
  schedule_push();
}

void WalkEnv::reset(uint64_t seed, std::span<float> obs) {
  // The curriculum: the episode just ended (if any) ran its full length and tracked well.
  if (config_.curriculum && steps_ >= episode_steps_ && !info_.terminated &&
      episode_tracking_ / steps_ >= config_.curriculum_threshold)
    level_ = std::min(1.0, level_ + config_.curriculum_step);
  episode_tracking_ = 0;
  seed_ = seed;
  sim_.reset(seed);
  rng_ = Rng(derive_seed("walk-env", seed, 0));
  steps_ = 0;
  draw_command();
  push_rng_ = Rng(derive_seed("walk-env-push", seed, 0));
  schedule_push();
  input_.reset();
  last_qd_.fill(0);
  air_time_.fill(0);
  last_contact_.fill(false);
  info_ = WalkStepInfo{};
  write_obs(obs);
}

void WalkEnv::write_obs(std::span<float> obs) {
  const Observation o = sim_.observe();
  sim_.clear_imu();  // nobody reads the IMU extension here; clearing keeps its noise stream running
  input_.write(o, command_, sim_.truth(), obs);
}

StepOutcome WalkEnv::step(std::span<const float> action, std::span<float> obs) {
  WalkStepInfo s;
  s.command = command_;
  s.last_action = input_.last_action();
  const JointTargets targets = input_.targets(action, stand_);
  s.action = input_.last_action();
  push_if_due();
  const StepStatus status = sim_.step(targets);
  ++steps_;

  const mjModel* m = sim_.model();
  const mjData* d = sim_.data();
  const RobotIndex& ix = sim_.index();
  const Privileged p = sim_.truth();
  s.lin_vel = {p.vx, p.vy, p.vz};
  s.height = p.h;
  for (int i = 0; i < 3; ++i) s.ang_vel[i] = d->qvel[3 + i];  // the free joint's angular velocity: trunk frame
  const double* R = d->xmat + 9 * ix.trunk_body;
  for (int i = 0; i < 3; ++i) s.gravity[i] = -R[6 + i];
  const double dt = config_.policy_dt();
  for (int k = 0; k < kNumJoints; ++k) {
    const double qd = d->qvel[ix.dof_adr[k]];
    s.joint_acc[k] = (qd - last_qd_[k]) / dt;
    last_qd_[k] = qd;
    s.torques[k] = sim_.last_torques()[k];
  }
  std::array<bool, kNumLegs> contact{};
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& con = d->contact[i];
    int other = con.geom1 == ix.floor_geom ? con.geom2 : con.geom2 == ix.floor_geom ? con.geom1 : -1;
    if (other < 0) continue;
    int leg = static_cast<int>(std::find(ix.foot_geom.begin(), ix.foot_geom.end(), other) - ix.foot_geom.begin());
    if (leg == kNumLegs) {  // the calf's box ends just above its foot sphere: a touch there is the foot's
      for (int l = 0; l < kNumLegs; ++l) {
        const int f = ix.foot_geom[l];
        if (m->geom_bodyid[other] == m->geom_bodyid[f] &&
            mju_dist3(con.pos, d->geom_xpos + 3 * f) < kFootZone + m->geom_size[3 * f])
          leg = l;
      }
    }
    if (leg < kNumLegs) {
      contact[leg] = true;
    } else if (m->geom_bodyid[other] == ix.trunk_body) {
      s.trunk_contact = true;
    } else {
      ++s.collisions;
    }
  }
  for (int leg = 0; leg < kNumLegs; ++leg) {  // legged_gym's contact filter and air time
    const bool filtered = contact[leg] || last_contact_[leg];
    last_contact_[leg] = contact[leg];
    s.first_contact[leg] = air_time_[leg] > 0 && filtered;
    air_time_[leg] += dt;
    s.air_time_at_contact[leg] = air_time_[leg];
    if (filtered) air_time_[leg] = 0;
  }

  const double cos_tilt = -s.gravity[2];  // the trunk z axis against the vertical
  s.terminated = status.diverged || cos_tilt < std::cos(config_.max_tilt_degrees * kPi / 180.0) ||
                 s.height < config_.min_height || (config_.terminate_on_trunk_contact && s.trunk_contact);

  double reward = 0;
  const auto& names = walk_reward_names();
  for (size_t i = 0; i < names.size(); ++i) {
    const double w = config_.reward_scales[i];
    if (w == 0) continue;
    const double term = w * dt * walk_reward_term(names[i], s, config_);
    tally_.terms[i] += term;
    reward += term;
  }
  if (config_.only_positive_rewards) reward = std::max(0.0, reward);
  episode_tracking_ += walk_reward_term("tracking_lin_vel", s, config_);
  tally_.steps += 1;
  tally_.vx_sq += square(s.command[0] - s.lin_vel[0]);
  tally_.vy_sq += square(s.command[1] - s.lin_vel[1]);
  tally_.yaw_sq += square(s.command[2] - s.ang_vel[2]);

  info_ = s;
  const bool truncated = steps_ >= episode_steps_;
  if (!s.terminated && !truncated && steps_ >= next_resample_) draw_command();
  write_obs(obs);
  return {static_cast<float>(reward), s.terminated, truncated && !s.terminated};
}

WalkEnv::Tally WalkEnv::take_tally() {
  Tally t = tally_;
  tally_ = Tally{};
  tally_.terms.assign(walk_reward_names().size(), 0.0);
  return t;
}

nlohmann::json WalkEnv::save_state() const {
  const SimState s = sim_.save_state();
  nlohmann::json history = nlohmann::json::array();
  for (const auto& row : input_.history()) history.push_back(row);
  return {{"sim",
           {{"seed", s.seed},
            {"time", s.time},
            {"qpos", s.qpos},
            {"qvel", s.qvel},
            {"act", s.act},
            {"ctrl", s.ctrl},
            {"qacc_warmstart", s.qacc_warmstart},
            {"qfrc_applied", s.qfrc_applied},
            {"xfrc_applied", s.xfrc_applied},
            {"sensor_rng", s.sensors.rng},
            {"gyro_bias", s.sensors.gyro_bias},
            {"accel_bias", s.sensors.accel_bias},
            {"torques", s.torques},
            {"divergences", s.divergences}}},
          {"seed", seed_},
          {"rng", rng_.state()},
          {"command", command_},
          {"steps", steps_},
          {"next_resample", next_resample_},
          {"last_action", input_.last_action()},
          {"last_qd", last_qd_},
          {"air_time", air_time_},
          {"last_contact", last_contact_},
          {"history", history},
          {"push_rng", push_rng_.state()},
          {"next_push", next_push_},
          {"level", level_},
          {"episode_tracking", episode_tracking_}};
}

void WalkEnv::load_state(const nlohmann::json& j) {
  try {
    const nlohmann::json& js = j.at("sim");
    SimState s;
    s.seed = js.at("seed").get<uint64_t>();
    s.time = js.at("time").get<double>();
    s.qpos = js.at("qpos").get<std::vector<double>>();
    s.qvel = js.at("qvel").get<std::vector<double>>();
    s.act = js.at("act").get<std::vector<double>>();
    s.ctrl = js.at("ctrl").get<std::vector<double>>();
    s.qacc_warmstart = js.at("qacc_warmstart").get<std::vector<double>>();
    s.qfrc_applied = js.at("qfrc_applied").get<std::vector<double>>();
    s.xfrc_applied = js.at("xfrc_applied").get<std::vector<double>>();
    s.sensors.rng = js.at("sensor_rng").get<uint64_t>();
    s.sensors.gyro_bias = js.at("gyro_bias").get<std::array<double, 3>>();
    s.sensors.accel_bias = js.at("accel_bias").get<std::array<double, 3>>();
    s.torques = js.at("torques").get<std::array<double, kNumJoints>>();
    s.divergences = js.at("divergences").get<int>();
    const auto history = j.at("history").get<std::vector<std::array<float, kObsDim>>>();
    if (config_.io.observations == WalkObservations::Implicit && static_cast<int>(history.size()) != config_.io.history)
      throw std::invalid_argument("history has " + std::to_string(history.size()) + " rows, the config " +
                                  std::to_string(config_.io.history));
    const int steps = j.at("steps").get<int>(), next_resample = j.at("next_resample").get<int>();
    if (steps < 0 || steps > episode_steps_) throw std::invalid_argument("steps out of range");
    const auto seed = j.at("seed").get<uint64_t>();
    const auto rng = j.at("rng").get<uint64_t>();
    const auto command = j.at("command").get<std::array<double, 3>>();
    const auto last_action = j.at("last_action").get<std::array<double, kNumJoints>>();
    const auto last_qd = j.at("last_qd").get<std::array<double, kNumJoints>>();
    const auto air_time = j.at("air_time").get<std::array<double, kNumLegs>>();
    const auto last_contact = j.at("last_contact").get<std::array<bool, kNumLegs>>();
    const auto level = j.at("level").get<double>(), episode_tracking = j.at("episode_tracking").get<double>();
    // States written before pushes existed have no push entries (their runs had no pushes).
    const auto push_rng = j.value("push_rng", push_rng_.state());
    const int next_push = j.value("next_push", next_push_);
    sim_.restore(s);  // after every entry is read: a malformed state leaves the env as it was
    seed_ = seed;
    rng_.set_state(rng);
    command_ = command;
    steps_ = steps;
    next_resample_ = next_resample;
    last_qd_ = last_qd;
    air_time_ = air_time;
    last_contact_ = last_contact;
    push_rng_.set_state(push_rng);
    next_push_ = next_push;
    level_ = level;
    episode_tracking_ = episode_tracking;
    info_.terminated = false;  // a saved env is mid-episode (the trainer resets it after an end)
    input_.restore(last_action, {history.begin(), history.end()});
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(std::string("walk env state: ") + e.what());
  } catch (const std::invalid_argument& e) {
    throw FormatError(std::string("walk env state: ") + e.what());
  }
}

}  // namespace set
