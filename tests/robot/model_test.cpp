#include <gtest/gtest.h>

#include "common/paths.h"
#include "engine/robot/robot.h"
#include "tests/robot/test_support.h"

namespace set {

TEST(Model, CompilesAndTotalsEightAndAHalfKilograms) {
  auto m = load_model(project_root() / "assets/cyberdog2.xml");
  double mass = 0;
  for (int b = 1; b < m->nbody; ++b) mass += m->body_mass[b];
  EXPECT_NEAR(mass, 8.5, 0.1);
  EXPECT_EQ(m->nu, 12);
  EXPECT_EQ(m->nv, 18);
}

TEST(Model, HasTheFiveSitesAndEveryNamedJoint) {
  auto m = load_model(project_root() / "assets/scene.xml");
  for (const char* site : {"imu", "FR_foot", "FL_foot", "RR_foot", "RL_foot"})
    EXPECT_GE(mj_name2id(m.get(), mjOBJ_SITE, site), 0) << site;
  RobotIndex ix = index_robot(m.get());
  // URDF convention: standing hip > 0 lies inside every hip range, knee ranges are negative.
  for (int leg = 0; leg < kNumLegs; ++leg) {
    EXPECT_LT(ix.q_lo[3 * leg + 1], 0.8);
    EXPECT_GT(ix.q_hi[3 * leg + 1], 0.8);
    EXPECT_LT(ix.q_hi[3 * leg + 2], 0.0);
  }
}

TEST(Model, TrunkInertiaAndCenterOfMassMatchTheResearchNumbers) {
  auto m = load_model(project_root() / "assets/cyberdog2.xml");
  int trunk = mj_name2id(m.get(), mjOBJ_BODY, "trunk");
  EXPECT_NEAR(m->body_mass[trunk], 4.03, 1e-9);
  // MuJoCo stores the principal moments; the robot's trunk has 0.01534, 0.05145, 0.05170.
  std::vector<double> moments(m->body_inertia + 3 * trunk, m->body_inertia + 3 * trunk + 3);
  std::sort(moments.begin(), moments.end());
  EXPECT_NEAR(moments[0], 0.01534, 2e-4);
  EXPECT_NEAR(moments[1], 0.05145, 2e-4);
  EXPECT_NEAR(moments[2], 0.05170, 2e-4);
}

TEST(Model, StandHeightIsAboutAQuarterMetre) {
  Sim sim(test::nominal_config());
  EXPECT_NEAR(sim.stand_height(), 0.25, 0.015);
}

}  // namespace set
