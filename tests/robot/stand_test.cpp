#include <gtest/gtest.h>

#include "tests/robot/test_support.h"

namespace set {

namespace {
// Static feed-forward: each foot carries a quarter of the weight, τ = −Jᵀ f at the stand pose.
void add_weight_feedforward(const Sim& sim, JointTargets& t) {
  const mjModel* m = sim.model();
  DataPtr d(mj_makeData(m));
  mju_copy(d->qpos, sim.data()->qpos, m->nq);
  mj_forward(m, d.get());
  double force = sim.total_mass() * 9.81 / 4;
  std::vector<double> jac(3 * m->nv);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    mj_jacSite(m, d.get(), jac.data(), nullptr, sim.index().foot_site[leg]);
    for (int j = 0; j < 3; ++j) {
      int k = 3 * leg + j;
      t.tau_ff[k] = -jac[2 * m->nv + sim.index().dof_adr[k]] * force;
    }
  }
}
}  // namespace

TEST(Stand, PdAtStandPoseHoldsTrunkHeightWithinOneCentimetreForFiveSeconds) {
  Sim sim(test::nominal_config());
  sim.reset(3);
  JointTargets hold = test::stand_targets(sim.config().robot);
  add_weight_feedforward(sim, hold);
  double lowest = 1, highest = 0;
  while (sim.time() < 5.0) {
    ASSERT_FALSE(sim.step(hold).diverged);
    if (sim.time() > 0.3) {  // after the drop of 0.1 mm and the settling transient
      lowest = std::min(lowest, sim.truth().h);
      highest = std::max(highest, sim.truth().h);
    }
  }
  EXPECT_GT(lowest, sim.stand_height() - 0.01);
  EXPECT_LT(highest, sim.stand_height() + 0.01);
  for (bool c : sim.foot_contacts()) EXPECT_TRUE(c);
  EXPECT_FALSE(sim.trunk_touches_floor()) << "standing on its feet";
}

TEST(Stand, ARobotLyingOnItsBackOrSideHasItsTrunkOnTheFloor) {
  for (InitialPose pose : {InitialPose::Back, InitialPose::Side}) {
    Sim sim(test::nominal_config());
    sim.reset(3, pose);
    JointTargets limp;
    while (sim.time() < 1.0) sim.step(limp);
    EXPECT_TRUE(sim.trunk_touches_floor()) << (pose == InitialPose::Back ? "back" : "side");
  }
}

TEST(Stand, WithoutTorqueTheRobotCollapses) {
  Sim sim(test::nominal_config());
  sim.reset(3);
  JointTargets limp;  // zero gains, zero feed-forward
  while (sim.time() < 2.0) sim.step(limp);
  EXPECT_LT(sim.truth().h, sim.stand_height() - 0.08);
}

}  // namespace set
