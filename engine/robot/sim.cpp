#include "engine/robot/sim.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace set {

namespace {
void ignore_warning(const char*) {}

int warning_total(const mjData* d) {
  return d->warning[mjWARN_BADQPOS].number + d->warning[mjWARN_BADQVEL].number +
         d->warning[mjWARN_BADQACC].number;
}
}  // namespace

Sim::Sim(const EngineConfig& config)
    : config_(config),
      base_model_(load_model(config.root / config.robot.model)),
      model_(mj_copyModel(nullptr, base_model_.get())),
      data_(mj_makeData(model_.get())),
      index_(index_robot(model_.get())),
      sensors_(model_.get(), index_, config.sensors) {
  model_->opt.timestep = 1.0 / config_.sim.physics_hz;
  base_model_->opt.timestep = model_->opt.timestep;
  mju_user_warning = ignore_warning;  // divergence is detected from d->warning and handled here
  place(InitialPose::Stand);
  mj_forward(model_.get(), data_.get());
  stand_height_ = data_->xipos[3 * index_.trunk_body + 2];
  reset(0);
}

double Sim::total_mass() const {
  double m = 0;
  for (int b = 1; b < model_->nbody; ++b) m += model_->body_mass[b];
  return m;
}

void Sim::place(InitialPose pose) {
  mjModel* m = model_.get();
  mjData* d = data_.get();
  mj_resetData(m, d);
  auto q = stand_joint_pose(config_.robot);
  if (pose != InitialPose::Stand) q = {0, 1.38, -2.5, 0, 1.38, -2.5, 0, 1.38, -2.5, 0, 1.38, -2.5};  // folded
  for (int k = 0; k < kNumJoints; ++k) d->qpos[index_.qpos_adr[k]] = q[k];
  double* quat = d->qpos + 3;  // the free joint's orientation
  quat[0] = 1;
  quat[1] = quat[2] = quat[3] = 0;
  if (pose == InitialPose::Side) {  // rolled 90° onto the right side
    quat[0] = std::sqrt(0.5);
    quat[1] = std::sqrt(0.5);
  } else if (pose == InitialPose::Back) {  // upside down
    quat[0] = 0;
    quat[1] = 1;
  }
  d->qpos[2] = 0;
  mj_kinematics(m, d);
  // Lift so the lowest point touches z = 0: standing, the feet (exact spheres); lying, any geom
  // by its bounding sphere (the robot then settles a few millimetres).
  double lowest = 1e9;
  for (int g = 0; g < m->ngeom; ++g) {
    bool foot = std::find(index_.foot_geom.begin(), index_.foot_geom.end(), g) != index_.foot_geom.end();
    if (g == index_.floor_geom || (pose == InitialPose::Stand && !foot)) continue;
    lowest = std::min(lowest, d->geom_xpos[3 * g + 2] - m->geom_rbound[g]);
  }
  d->qpos[2] = -lowest + 1e-4;
}

void Sim::reset(uint64_t seed, InitialPose pose) {
  seed_ = seed;
  pose_ = pose;
  Rng rng(derive_seed("sim-domain", seed, 0));
  domain_ = draw_domain(config_.randomization, rng);
  apply_domain(domain_, base_model_.get(), model_.get(), data_.get(), index_);
  place(pose);
  pushes_.clear();
  imu_ = ImuExtension{};
  imu_.dt = model_->opt.timestep;
  torques_ = {};
  sensors_.reset(derive_seed("sim-sensors", seed, 0), domain_.gyro_bias, domain_.accel_bias);
  qpos_integrated_.assign(data_->qpos, data_->qpos + model_->nq);
  mj_forward(model_.get(), data_.get());
  warnings_seen_ = warning_total(data_.get());
}

void Sim::apply_pushes() {
  double t = data_->time;
  double* xfrc = data_->xfrc_applied + 6 * index_.trunk_body;
  for (int i = 0; i < 6; ++i) xfrc[i] = 0;
  const double* R = data_->xmat + 9 * index_.trunk_body;
  for (const auto& p : pushes_) {
    if (t < p.start || t >= p.start + p.duration) continue;
    for (int i = 0; i < 3; ++i) {
      double f = p.force[i], tau = p.torque[i];
      if (p.body_frame) {
        f = R[3 * i] * p.force[0] + R[3 * i + 1] * p.force[1] + R[3 * i + 2] * p.force[2];
        tau = R[3 * i] * p.torque[0] + R[3 * i + 1] * p.torque[1] + R[3 * i + 2] * p.torque[2];
      }
      xfrc[i] += f;
      xfrc[3 + i] += tau;
    }
  }
  // A push is dropped after the substep that last applies it (the next substep starts at t + h),
  // so a state can be saved right after it.
  const double next = t + model_->opt.timestep;
  std::erase_if(pushes_, [next](const Push& p) { return next >= p.start + p.duration; });
}

double Sim::pending_push_impulse() const {
  double total = 0;
  for (const auto& p : pushes_) {
    const double left = std::min(p.duration, p.start + p.duration - data_->time);
    if (left > 0) total += force_magnitude(p) * left;
  }
  return total;
}

bool Sim::state_is_bad() const {
  if (warning_total(data_.get()) != warnings_seen_) return true;
  for (int i = 0; i < model_->nv; ++i)
    if (!std::isfinite(data_->qvel[i]) || std::abs(data_->qvel[i]) > config_.sim.divergence_speed) return true;
  for (int i = 0; i < model_->nq; ++i)
    if (!std::isfinite(data_->qpos[i])) return true;
  return false;
}

StepStatus Sim::step(const JointTargets& targets) {
  mjModel* m = model_.get();
  mjData* d = data_.get();
  double q[kNumJoints], qd[kNumJoints];
  for (int sub = 0; sub < config_.sim.physics_per_policy(); ++sub) {
    // Invariant: position and velocity stages are valid for the current state (mj_step1 done).
    for (int k = 0; k < kNumJoints; ++k) {
      q[k] = d->qpos[index_.qpos_adr[k]];
      qd[k] = d->qvel[index_.dof_adr[k]];
    }
    compute_torques(targets, q, qd, config_.robot, domain_.motor_strength, domain_.kp_scale, domain_.kd_scale,
                    torques_.data());
    bool finite = true;
    for (int k = 0; k < kNumJoints; ++k) {
      finite &= std::isfinite(torques_[k]);
      d->ctrl[index_.actuator[k]] = torques_[k];
    }
    if (!finite) return diverge();
    apply_pushes();
    mj_step2(m, d);
    sensors_.sample_imu(d, m->opt.timestep, imu_);  // gyro and accelerometer of the state just left
    std::copy_n(d->qpos, m->nq, qpos_integrated_.begin());  // before mj_step1 renormalizes the quaternion
    mj_step1(m, d);
    if (state_is_bad()) return diverge();
  }
  return {};
}

StepStatus Sim::diverge() {
  ++divergences_;
  const double t = data_->time;
  reset(seed_, pose_);
  data_->time = t;  // the clock goes on: a loop that runs to a sim time always ends
  return {true};
}

namespace {
std::vector<double> copy_of(const mjtNum* values, int count) { return std::vector<double>(values, values + count); }
void copy_into(const std::vector<double>& from, mjtNum* to, int count, const char* what) {
  if (static_cast<int>(from.size()) != count)
    throw std::invalid_argument(std::string("Sim::restore: ") + what + " has " + std::to_string(from.size()) +
                                " values, the model " + std::to_string(count));
  std::copy(from.begin(), from.end(), to);
}
}  // namespace

SimState Sim::save_state() const {
  if (!pushes_.empty()) throw std::logic_error("Sim::save_state: pushes are pending");
  const mjModel* m = model_.get();
  const mjData* d = data_.get();
  SimState s;
  s.seed = seed_;
  s.pose = pose_;
  s.time = d->time;
  s.qpos = qpos_integrated_;  // what mj_step1 normalized into d->qpos: normalizing twice can move a bit
  s.qvel = copy_of(d->qvel, m->nv);
  s.act = copy_of(d->act, m->na);
  s.ctrl = copy_of(d->ctrl, m->nu);
  s.qacc_warmstart = copy_of(d->qacc_warmstart, m->nv);
  s.qfrc_applied = copy_of(d->qfrc_applied, m->nv);
  s.xfrc_applied = copy_of(d->xfrc_applied, 6 * m->nbody);
  s.sensors = sensors_.state();
  s.torques = torques_;
  s.divergences = divergences_;
  return s;
}

void Sim::restore(const SimState& s) {
  reset(s.seed, s.pose);  // the domain, drawn from the seed
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  copy_into(s.qpos, d->qpos, m->nq, "qpos");
  copy_into(s.qvel, d->qvel, m->nv, "qvel");
  copy_into(s.act, d->act, m->na, "act");
  copy_into(s.ctrl, d->ctrl, m->nu, "ctrl");
  copy_into(s.qfrc_applied, d->qfrc_applied, m->nv, "qfrc_applied");
  copy_into(s.xfrc_applied, d->xfrc_applied, 6 * m->nbody, "xfrc_applied");
  d->time = s.time;
  // The position and velocity stages, as mj_step1 left them (step() relies on them): mj_forward runs
  // the same stages on the same qpos (normalizing its quaternion in place as mj_step1 did); its
  // acceleration stage is recomputed by the next mj_step2, and the warm start is put back after it.
  qpos_integrated_ = s.qpos;
  mj_forward(model_.get(), d);
  copy_into(s.qacc_warmstart, d->qacc_warmstart, m->nv, "qacc_warmstart");
  sensors_.set_state(s.sensors);
  torques_ = s.torques;
  divergences_ = s.divergences;
  warnings_seen_ = warning_total(d);
}

namespace {

// The geom a contact presses against the floor, or -1 when the floor is not one of its two.
int on_floor(const mjContact& con, int floor_geom) {
  return con.geom1 == floor_geom ? con.geom2 : con.geom2 == floor_geom ? con.geom1 : -1;
}

}  // namespace

std::array<bool, kNumLegs> Sim::foot_contacts() const {
  std::array<bool, kNumLegs> c{};
  for (int i = 0; i < data_->ncon; ++i) {
    const int other = on_floor(data_->contact[i], index_.floor_geom);
    for (int leg = 0; leg < kNumLegs; ++leg) c[leg] |= other >= 0 && other == index_.foot_geom[leg];
  }
  return c;
}

bool Sim::trunk_touches_floor() const {
  for (int i = 0; i < data_->ncon; ++i) {
    const int other = on_floor(data_->contact[i], index_.floor_geom);
    if (other >= 0 && model_->geom_bodyid[other] == index_.trunk_body) return true;
  }
  return false;
}

int Sim::non_foot_floor_geom() const {
  for (int i = 0; i < data_->ncon; ++i) {
    const mjContact& con = data_->contact[i];
    const int other = on_floor(con, index_.floor_geom);
    if (other < 0 || model_->geom_bodyid[other] == 0) continue;  // not the floor, or another world geom
    if (std::find(index_.foot_geom.begin(), index_.foot_geom.end(), other) != index_.foot_geom.end()) continue;
    // The calf's lower end lies beside its foot sphere: a contact there is the foot's.
    bool at_a_foot = false;
    for (int foot : index_.foot_geom) {
      if (model_->geom_bodyid[foot] != model_->geom_bodyid[other]) continue;
      const double* f = data_->geom_xpos + 3 * foot;
      const double dx = con.pos[0] - f[0], dy = con.pos[1] - f[1], dz = con.pos[2] - f[2];
      at_a_foot |= std::sqrt(dx * dx + dy * dy + dz * dz) < kFootEndRadius;
    }
    if (!at_a_foot) return other;
  }
  return -1;
}

}  // namespace set
