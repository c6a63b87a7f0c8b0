#include <gtest/gtest.h>

#include <cstring>

#include "tests/robot/test_support.h"

namespace set {

namespace {
std::vector<double> run(uint64_t seed, int ticks, EngineConfig config = load_engine_config(project_root())) {
  Sim sim(config);
  sim.reset(seed);
  JointTargets hold = test::stand_targets(config.robot);
  sim.push(push_for_velocity_change({0.3, 0.2, 0}, sim.total_mass(), 0.2, 0.1));
  std::vector<double> trace;
  for (int i = 0; i < ticks; ++i) {
    sim.step(hold);
    Observation o = sim.observe();
    trace.insert(trace.end(), sim.data()->qpos, sim.data()->qpos + sim.model()->nq);
    trace.insert(trace.end(), o.values.begin(), o.values.end());
  }
  return trace;
}
}  // namespace

TEST(Sim, SameSeedGivesBitIdenticalTrajectories) {
  auto a = run(11, 500), b = run(11, 500);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(0, std::memcmp(a.data(), b.data(), a.size() * sizeof(double)));
}

TEST(Sim, DifferentSeedsDiffer) {
  auto a = run(11, 200), b = run(12, 200);
  EXPECT_NE(0, std::memcmp(a.data(), b.data(), a.size() * sizeof(double)));
}

TEST(Sim, ResetRestoresTheSameEpisode) {
  Sim sim(load_engine_config(project_root()));
  JointTargets hold = test::stand_targets(sim.config().robot);
  sim.reset(4);
  for (int i = 0; i < 100; ++i) sim.step(hold);
  auto first = sim.truth();
  sim.reset(4);
  EXPECT_EQ(sim.time(), 0.0);
  for (int i = 0; i < 100; ++i) sim.step(hold);
  EXPECT_EQ(first.h, sim.truth().h);
  EXPECT_EQ(first.vx, sim.truth().vx);
}

TEST(Sim, RandomizationChangesFrictionAndMassWithinTheirRanges) {
  Sim sim(load_engine_config(project_root()));
  const auto& r = sim.config().randomization;
  double nominal_mass = 0;
  {
    Sim plain(test::nominal_config());
    nominal_mass = plain.total_mass();
  }
  bool any_heavier = false;
  for (uint64_t seed = 0; seed < 20; ++seed) {
    sim.reset(seed);
    double mu = sim.model()->geom_friction[3 * sim.index().floor_geom];
    EXPECT_GE(mu, r.friction[0]);
    EXPECT_LE(mu, r.friction[1]);
    EXPECT_LE(sim.total_mass(), nominal_mass + r.payload_mass[1] + 1e-9);
    any_heavier |= sim.total_mass() > nominal_mass + 0.05;
    EXPECT_GE(sim.domain().motor_strength, r.motor_strength[0]);
  }
  EXPECT_TRUE(any_heavier);
}

TEST(Sim, NanTargetsDivergeAndPutTheRobotBackAtRestKeepingTheClock) {
  Sim sim(test::nominal_config());
  sim.reset(2);
  const JointTargets good = test::stand_targets(sim.config().robot);
  for (int i = 0; i < 10; ++i) ASSERT_FALSE(sim.step(good).diverged);
  const double before = sim.time();
  JointTargets bad = good;
  bad.tau_ff[4] = std::nan("");
  StepStatus status;
  for (int i = 0; i < 20 && !status.diverged; ++i) status = sim.step(bad);
  EXPECT_TRUE(status.diverged);
  EXPECT_EQ(sim.divergences(), 1);
  EXPECT_NEAR(sim.time(), before, 1e-9) << "a loop that runs to a sim time must still end";
  EXPECT_TRUE(std::isfinite(sim.truth().h));
  EXPECT_FALSE(sim.step(good).diverged);
}

TEST(Sim, ImuExtensionCollectsOnePhysicsRateSamplePerStep) {
  Sim sim(test::nominal_config());
  sim.reset(1);
  JointTargets hold = test::stand_targets(sim.config().robot);
  for (int i = 0; i < 250; ++i) sim.step(hold);  // settle
  sim.clear_imu();
  for (int i = 0; i < sim.config().sim.policy_per_estimator(); ++i) sim.step(hold);
  EXPECT_EQ(sim.imu().count, sim.config().sim.physics_hz / sim.config().sim.estimator_hz);
  // Standing still, the accelerometer reads +g upwards (specific force) in the body frame.
  double mean_z = 0;
  for (int i = 0; i < sim.imu().count; ++i) mean_z += sim.imu().accel[i][2] / sim.imu().count;
  EXPECT_NEAR(mean_z, 9.81, 0.1);
  sim.clear_imu();
  EXPECT_EQ(sim.imu().count, 0);
}

TEST(Push, KnownImpulseInTheAirChangesLinearMomentumByThatImpulse) {
  EngineConfig config = test::nominal_config();
  Sim sim(config);
  sim.reset(1);
  sim.mutable_model_for_tests()->opt.gravity[2] = 0;  // weightless, so no contacts arise
  const mjModel* m = sim.model();
  auto momentum = [&] {
    std::array<double, 3> p{};
    for (int b = 1; b < m->nbody; ++b) {
      double v[6];
      mj_objectVelocity(m, sim.data(), mjOBJ_BODY, b, v, 0);
      for (int i = 0; i < 3; ++i) p[i] += m->body_mass[b] * v[3 + i];
    }
    return p;
  };
  JointTargets hold = test::stand_targets(config.robot);
  Push p;
  p.force = {6.0, -4.0, 10.0};  // up and away from the floor
  p.start = 0.05;
  p.duration = 0.1;
  sim.push(p);
  for (int i = 0; i < 20; ++i) sim.step(hold);
  auto before = momentum();
  for (int i = 0; i < 100; ++i) sim.step(hold);
  auto after = momentum();
  EXPECT_EQ(sim.data()->ncon, 0);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(after[i] - before[i], p.force[i] * p.duration, 0.05 * std::abs(p.force[i] * p.duration));
  EXPECT_EQ(sim.data()->xfrc_applied[6 * sim.index().trunk_body + 2], 0.0);  // cleared afterwards
}

}  // namespace set
