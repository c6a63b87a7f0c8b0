#pragma once
// The baseline the physics benchmarks measure beside their loop: bare mj_step on a copy of the
// sim's model from its pose at reset, with a plain joint PD to the pose q written to ctrl so that
// the robot stands (its contacts as in the loop measured), put back every reset_after s of sim
// time. Counts physics_steps_per_s.
#include <benchmark/benchmark.h>

#include <array>

#include "engine/robot/sim.h"

namespace set::bench {

using JointArray = std::array<double, kNumJoints>;

inline void bare_mj_step(benchmark::State& state, const Sim& sim, const JointArray& q, const JointArray& kp,
                         const JointArray& kd, double reset_after) {
  ModelPtr m(mj_copyModel(nullptr, sim.model()));
  DataPtr d(mj_makeData(m.get()));
  mju_copy(d->qpos, sim.data()->qpos, m->nq);
  const auto& ix = sim.index();
  for (auto _ : state) {
    for (int k = 0; k < kNumJoints; ++k)
      d->ctrl[ix.actuator[k]] = kp[k] * (q[k] - d->qpos[ix.qpos_adr[k]]) - kd[k] * d->qvel[ix.dof_adr[k]];
    mj_step(m.get(), d.get());
    if (d->time > reset_after) {
      mju_copy(d->qpos, sim.data()->qpos, m->nq);
      mju_zero(d->qvel, m->nv);
      d->time = 0;
    }
  }
  state.counters["physics_steps_per_s"] = benchmark::Counter(state.iterations(), benchmark::Counter::kIsRate);
}

}  // namespace set::bench
