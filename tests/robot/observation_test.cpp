#include <gtest/gtest.h>

#include <cmath>

#include "engine/robot/sensors.h"
#include "tests/robot/test_support.h"

namespace set {

namespace {
struct Fixture {
  ModelPtr m = load_model(project_root() / "assets/scene.xml");
  DataPtr d{mj_makeData(m.get())};
  RobotIndex ix = index_robot(m.get());
  SensorConfig noise_off = [] {
    SensorConfig c;
    c.enabled = false;
    return c;
  }();
};
}  // namespace

TEST(Observation, HasTheDimensionsOfTheDesign) {
  EXPECT_EQ(kObsDim, 3 + 3 + 12 + 12 + 12 + 5);
  EXPECT_EQ(Observation::kCmd + 5, kObsDim);
  EXPECT_EQ(kPrivDim, 4);
}

TEST(Observation, KnownRollAndPitchGiveTheExpectedProjectedGravity) {
  Fixture f;
  SensorModel sensors(f.m.get(), f.ix, f.noise_off);
  const double angle = 0.4;
  // Roll by +angle about x: gravity in the body frame is (0, −sin, −cos).
  f.d->qpos[2] = 1.0;
  f.d->qpos[3] = std::cos(angle / 2);
  f.d->qpos[4] = std::sin(angle / 2);
  mj_forward(f.m.get(), f.d.get());
  Observation o = sensors.observe(f.d.get());
  EXPECT_NEAR(o.gravity(0), 0.0, 1e-12);
  EXPECT_NEAR(o.gravity(1), -std::sin(angle), 1e-12);
  EXPECT_NEAR(o.gravity(2), -std::cos(angle), 1e-12);
  // Pitch nose-down by +angle about y: gravity in the body frame is (sin, 0, −cos).
  f.d->qpos[4] = 0;
  f.d->qpos[5] = std::sin(angle / 2);
  mj_forward(f.m.get(), f.d.get());
  o = sensors.observe(f.d.get());
  EXPECT_NEAR(o.gravity(0), std::sin(angle), 1e-12);
  EXPECT_NEAR(o.gravity(2), -std::cos(angle), 1e-12);
}

TEST(Observation, GyroReadsBodyAngularVelocityAndJointsAreCopiedInOrder) {
  Fixture f;
  SensorModel sensors(f.m.get(), f.ix, f.noise_off);
  f.d->qpos[2] = 1.0;
  f.d->qvel[3] = 0.3, f.d->qvel[4] = -0.2, f.d->qvel[5] = 1.1;  // free joint: body-frame ω
  for (int k = 0; k < kNumJoints; ++k) {
    f.d->qpos[f.ix.qpos_adr[k]] = 0.01 * (k + 1) * (k % 3 == 2 ? -60 : 1);
    f.d->qvel[f.ix.dof_adr[k]] = 0.1 * k;
  }
  mj_forward(f.m.get(), f.d.get());
  Observation o = sensors.observe(f.d.get());
  EXPECT_NEAR(o.omega(0), 0.3, 1e-12);
  EXPECT_NEAR(o.omega(1), -0.2, 1e-12);
  EXPECT_NEAR(o.omega(2), 1.1, 1e-12);
  for (int k = 0; k < kNumJoints; ++k) {
    EXPECT_DOUBLE_EQ(o.q(k), f.d->qpos[f.ix.qpos_adr[k]]);
    EXPECT_DOUBLE_EQ(o.qd(k), 0.1 * k);
  }
}

TEST(Observation, FeetAreForwardKinematicsInTheBodyFrameWhateverTheTrunkPose) {
  Fixture f;
  SensorModel sensors(f.m.get(), f.ix, f.noise_off);
  f.d->qpos[0] = 0.7, f.d->qpos[1] = -0.2, f.d->qpos[2] = 0.9;
  f.d->qpos[3] = std::cos(0.3), f.d->qpos[6] = std::sin(0.3);  // yawed trunk
  for (int k = 0; k < kNumJoints; ++k) f.d->qpos[f.ix.qpos_adr[k]] = std::array{0.1, 0.9, -1.6}[k % 3];
  mj_forward(f.m.get(), f.d.get());
  Observation o = sensors.observe(f.d.get());
  const double* R = f.d->xmat + 9 * f.ix.trunk_body;
  const double* origin = f.d->xpos + 3 * f.ix.trunk_body;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const double* w = f.d->site_xpos + 3 * f.ix.foot_site[leg];
    for (int i = 0; i < 3; ++i) {
      double body = R[i] * (w[0] - origin[0]) + R[3 + i] * (w[1] - origin[1]) + R[6 + i] * (w[2] - origin[2]);
      EXPECT_NEAR(o.foot(leg, i), body, 1e-9);
    }
    // Standing, the feet are below the hips: FR is in front and to the right.
  }
  EXPECT_GT(o.foot(0, 0), 0.1);
  EXPECT_LT(o.foot(0, 1), -0.1);
  EXPECT_LT(o.foot(0, 2), -0.15);
}

TEST(Observation, NoiseStaysWithinItsUniformScale) {
  Fixture f;
  SensorConfig c;  // defaults: noise on
  SensorModel noisy(f.m.get(), f.ix, c), exact(f.m.get(), f.ix, f.noise_off);
  noisy.reset(5, {}, {});
  f.d->qpos[2] = 1.0;
  mj_forward(f.m.get(), f.d.get());
  Observation truth = exact.observe(f.d.get());
  double max_q_err = 0;
  for (int i = 0; i < 200; ++i) {
    Observation o = noisy.observe(f.d.get());
    for (int k = 0; k < kNumJoints; ++k) max_q_err = std::max(max_q_err, std::abs(o.q(k) - truth.q(k)));
    EXPECT_LE(std::abs(o.gravity(2) - truth.gravity(2)), c.gravity);
    EXPECT_LE(std::abs(o.qd(3) - truth.qd(3)), c.qd);
  }
  EXPECT_LE(max_q_err, c.q);
  EXPECT_GT(max_q_err, 0.8 * c.q);  // the noise is really there
}

TEST(Privileged, BodyVelocityEqualsRotatedFiniteDifferenceOfTrunkCom) {
  Fixture f;
  // Without gravity: semi-implicit Euler moves positions with the new velocity, so under a
  // constant acceleration a the central difference lags by a·dt/2 (5 mm/s at 1 kHz under g).
  f.m->opt.gravity[2] = 0;
  f.d->qpos[2] = 1.5;
  f.d->qvel[0] = 0.8, f.d->qvel[1] = -0.4, f.d->qvel[2] = 0.6;  // world linear velocity
  f.d->qvel[3] = 1.5, f.d->qvel[4] = 2.0, f.d->qvel[5] = -1.0;  // body angular velocity
  mj_forward(f.m.get(), f.d.get());
  const int trunk = f.ix.trunk_body;
  const double dt = f.m->opt.timestep;
  std::vector<std::array<double, 3>> com;
  std::vector<Privileged> truth;
  std::vector<std::array<double, 9>> rot;
  for (int i = 0; i < 100; ++i) {
    com.push_back({f.d->xipos[3 * trunk], f.d->xipos[3 * trunk + 1], f.d->xipos[3 * trunk + 2]});
    truth.push_back(true_privileged(f.m.get(), f.d.get(), trunk));
    std::array<double, 9> R;
    std::copy(f.d->xmat + 9 * trunk, f.d->xmat + 9 * trunk + 9, R.begin());
    rot.push_back(R);
    mj_step(f.m.get(), f.d.get());
    mj_forward(f.m.get(), f.d.get());
  }
  for (int i = 1; i + 1 < 100; i += 7) {
    double fd[3], body[3];
    for (int a = 0; a < 3; ++a) fd[a] = (com[i + 1][a] - com[i - 1][a]) / (2 * dt);
    for (int a = 0; a < 3; ++a) body[a] = rot[i][a] * fd[0] + rot[i][3 + a] * fd[1] + rot[i][6 + a] * fd[2];
    EXPECT_NEAR(truth[i].vx, body[0], 1e-3);
    EXPECT_NEAR(truth[i].vy, body[1], 1e-3);
    EXPECT_NEAR(truth[i].vz, body[2], 1e-3);
    EXPECT_DOUBLE_EQ(truth[i].h, com[i][2]);
  }
}

}  // namespace set
