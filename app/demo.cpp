// set-inspector demo: a headless episode that prints live telemetry.
#include <chrono>
#include <cstdio>
#include <iostream>

#include "app/cli.h"
#include "app/commands.h"
#include "common/paths.h"
#include "engine/sim.h"

namespace set::app {

int demo(const Argv& argv) {
  const std::vector<cli::Flag> flags = {
      {"seconds", "S", "simulated duration", "5"},
      {"seed", "N", "episode seed", "1"},
      {"every", "S", "print a telemetry line every S simulated seconds", "0.25"},
  };
  cli::Args args(flags, argv);
  if (args.help()) {
    std::cout << cli::usage("demo", "Run a headless demo episode and print live telemetry.", flags);
    return 0;
  }
  double seconds = args.number("seconds", 0.01, 3600);
  double every = args.number("every", 0.001, 3600);
  auto seed = static_cast<uint64_t>(args.integer("seed", 0, 1LL << 62));

  Sim sim(load_engine_config(default_root()));
  sim.reset(seed);
  JointTargets hold;
  hold.q = stand_joint_pose(sim.config().robot);
  for (int k = 0; k < kNumJoints; ++k) {
    hold.kp[k] = sim.config().robot.default_kp[k % 3];
    hold.kd[k] = sim.config().robot.default_kd[k % 3];
  }
  std::printf("demo: seed %llu, %.1f kg, h*_walk %.3f m, friction %.2f (standing under joint PD)\n",
              static_cast<unsigned long long>(seed), sim.total_mass(), sim.stand_height(), sim.domain().friction);
  std::printf("%8s %8s %8s %8s %8s  %s\n", "t [s]", "h [m]", "vx", "vy", "vz", "contacts FR FL RR RL");
  auto wall_start = std::chrono::steady_clock::now();
  double next_print = 0;
  while (sim.time() < seconds) {
    if (sim.time() >= next_print) {
      auto p = sim.truth();
      auto c = sim.foot_contacts();
      std::printf("%8.3f %8.4f %8.3f %8.3f %8.3f  %d %d %d %d\n", sim.time(), p.h, p.vx, p.vy, p.vz, c[0], c[1], c[2],
                  c[3]);
      std::fflush(stdout);
      next_print += every;
    }
    sim.step(hold);
  }
  double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  std::printf("demo: %.2f s simulated in %.2f s wall (%.1fx real time)\n", sim.time(), wall, sim.time() / wall);
  return 0;
}

}  // namespace set::app
