#include "engine/robot/randomization.h"

namespace set {

DomainSample draw_domain(const RandomizationConfig& c, Rng& rng) {
  DomainSample s;
  if (!c.enabled) return s;
  s.friction = rng.uniform(c.friction[0], c.friction[1]);
  s.payload_mass = rng.uniform(c.payload_mass[0], c.payload_mass[1]);
  for (auto& x : s.payload_com_shift) x = rng.symmetric(c.payload_com_shift);
  s.motor_strength = rng.uniform(c.motor_strength[0], c.motor_strength[1]);
  s.kp_scale = rng.uniform(c.pd_gain_scale[0], c.pd_gain_scale[1]);
  s.kd_scale = rng.uniform(c.pd_gain_scale[0], c.pd_gain_scale[1]);
  for (auto& x : s.gyro_bias) x = rng.symmetric(c.gyro_bias);
  for (auto& x : s.accel_bias) x = rng.symmetric(c.accel_bias);
  return s;
}

void apply_domain(const DomainSample& s, const mjModel* base, mjModel* m, mjData* d, const RobotIndex& index) {
  int g = index.floor_geom;
  m->geom_friction[3 * g] = s.friction;
  // The payload is a point mass at the trunk CoM shifted by payload_com_shift: it moves the
  // trunk's CoM and adds the parallel-axis inertia.
  int b = index.trunk_body;
  double m0 = base->body_mass[b], mp = s.payload_mass, mt = m0 + mp;
  m->body_mass[b] = mt;
  double d2 = 0;
  for (int i = 0; i < 3; ++i) {
    m->body_ipos[3 * b + i] = base->body_ipos[3 * b + i] + mp / mt * s.payload_com_shift[i];
    d2 += s.payload_com_shift[i] * s.payload_com_shift[i];
  }
  double reduced = m0 * mp / mt;  // parallel axis about the new CoM, to first order (diagonal)
  for (int i = 0; i < 3; ++i)
    m->body_inertia[3 * b + i] = base->body_inertia[3 * b + i] + reduced * (d2 - s.payload_com_shift[i] * s.payload_com_shift[i]);
  mj_setConst(m, d);
}

}  // namespace set
