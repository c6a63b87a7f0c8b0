#pragma once
// Shared by the PPO walking tests: the shipped engine config, and a run config small enough for a
// unit test (2 envs x 8 steps, tiny networks, one thread).
#include "common/paths.h"
#include "engine/lab/training/walk_train_run.h"

namespace set::test {

inline const EngineConfig& shipped_engine() {
  static const EngineConfig e = load_engine_config(project_root());
  return e;
}

inline RlWalkConfig tiny_walk_run() {
  RlWalkConfig c = read_rl_walk_config(project_root() / "configs/training/rl_walk.json");
  c.trainer.num_envs = 2;
  c.trainer.ppo.steps_per_env = 8;
  c.trainer.actor_hidden = {16};
  c.trainer.critic_hidden = {16};
  c.trainer.threads = 1;
  return c;
}

}  // namespace set::test
