#include "engine/robot/episode.h"

#include <stdexcept>

#include "engine/robot/simple_estimators.h"

namespace set {

PolicyConfig policy_config_for(const EngineConfig& engine) {
  PolicyConfig c = load_policy_config(engine.root);
  c.stand_pose = engine.robot.stand_pose;
  c.torque_limit = engine.robot.torque_limit;
  auto model = load_model(engine.root / engine.robot.model);
  c.mass = 0;
  for (int b = 1; b < model->nbody; ++b) c.mass += model->body_mass[b];
  return c;
}

Episode::Episode(const EngineConfig& engine, const PolicyConfig& policy) : sim_(engine), policy_(policy) {
  policy_.set_dt(1.0 / engine.sim.policy_hz);
}

void Episode::add_estimator(std::unique_ptr<Estimator> estimator) {
  estimators_.push_back(std::move(estimator));
  faulted_.push_back(false);
  last_finite_.push_back(Privileged{policy_.config().stand.h_walk, 0, 0, 0});
}

std::unique_ptr<Estimator> Episode::make_builtin_estimator(const std::string& name) const {
  if (name == "truth") return std::make_unique<TruthEstimator>(sim_);
  if (name == "none") return std::make_unique<NoEstimator>(policy_.config().stand.h_walk);
  throw std::invalid_argument("unknown built-in estimator '" + name + "' (truth, none)");
}

void Episode::add_builtin_estimator(const std::string& name) { add_estimator(make_builtin_estimator(name)); }

void Episode::set_driver(int index) {
  if (index < 0 || index >= static_cast<int>(estimators_.size()))
    throw std::out_of_range("no estimator number " + std::to_string(index));
  driver_ = index;
  policy_.set_height_available(estimators_[index]->name() != "none");
}

void Episode::set_policy(const PolicyConfig& config) {
  const double dt = policy_.dt();
  policy_ = Policy(config);
  policy_.set_dt(dt);
  if (!estimators_.empty()) set_driver(driver_);  // the height availability of the driving estimator
}

void Episode::reset(uint64_t seed, InitialPose pose, StateId start) {
  if (estimators_.empty()) throw std::logic_error("an episode needs at least one estimator");
  sim_.reset(seed, pose);
  policy_.reset(start);
  for (auto& e : estimators_) e->reset();
  set_driver(driver_);
  command_ = Command{};
  tick_index_ = 0;
  diverged_at_ = -1;
  trigger_since_row_ = false;
  estimate_ = Privileged{policy_.config().stand.h_walk, 0, 0, 0};
  faults_.clear();
  faulted_.assign(estimators_.size(), false);
  last_finite_.assign(estimators_.size(), estimate_);
  row_ = TelemetryRow{};
  row_.estimates.resize(estimators_.size());
}

std::string Episode::set_command(const Command& command) {
  command_ = command;
  return clamp_command(command_, policy_.config().command_range);
}

std::string Episode::request_skill(Skill skill, std::optional<double> height) {
  const double target = height.value_or(policy_.default_height(skill));
  std::string refused = policy_.request_skill(skill, target);
  if (refused.empty()) command_.jump_height = target;
  return refused;
}

bool Episode::tick() {
  Observation o = sim_.observe();
  o.values[Observation::kCmd + 0] = command_.vx;
  o.values[Observation::kCmd + 1] = command_.vy;
  o.values[Observation::kCmd + 2] = command_.yaw_rate;
  o.values[Observation::kCmd + 3] = command_.jump_height;
  o.values[Observation::kCmd + 4] = policy_.jump_signal() ? 1.0 : 0.0;  // as it stood after the last tick
  const int per_estimator = sim_.config().sim.policy_per_estimator();
  bool estimator_tick = tick_index_ % per_estimator == 0;
  if (estimator_tick) {
    ImuExtension imu = sim_.imu();
    imu.stance_phase = policy_.stance_phase();
    row_.time = sim_.time();
    row_.truth = sim_.truth();
    for (size_t i = 0; i < estimators_.size(); ++i) {
      Privileged estimate = estimators_[i]->update(o, imu);
      if (!faulted_[i] && !estimate.finite()) {
        faulted_[i] = true;
        faults_.push_back(EstimatorFault{static_cast<int>(i), std::string(estimators_[i]->name()), row_.time});
      }
      if (!faulted_[i]) last_finite_[i] = estimate;
      row_.estimates[i] = last_finite_[i];
    }
    estimate_ = row_.estimates[driver_];
    row_.command = command_;
    row_.contacts = sim_.foot_contacts();
    row_.observation = o;
    row_.reset_triggered = trigger_since_row_;
    trigger_since_row_ = false;
    sim_.clear_imu();
  }
  JointTargets targets = policy_.update(o, estimate_, sim_.imu(), command_);
  trigger_since_row_ |= policy_.reset_triggered_this_tick();
  row_.state = policy_.state();
  if (sim_.step(targets).diverged) {
    if (diverged_at_ < 0) diverged_at_ = sim_.time();
    policy_.reset(StateId::Locomotion);
    for (auto& e : estimators_) e->reset();
  }
  ++tick_index_;
  return estimator_tick;
}

}  // namespace set
