// set-inspector demo: a headless episode that prints live telemetry.
#include <chrono>
#include <cstdio>
#include <iostream>

#include "app/cli.h"
#include "app/commands.h"
#include "common/paths.h"
#include "engine/robot/episode.h"

namespace set::app {

namespace {

int run_demo(const cli::Args& args) {
  double seconds = args.number("seconds", 0.01, 3600);
  double every = args.number("every", 0.001, 3600);
  double vx = args.number("vx", -1.0, 2.0);
  auto seed = static_cast<uint64_t>(args.integer("seed", 0, 1LL << 62));

  EngineConfig engine = load_engine_config(default_root());
  Episode episode(engine, policy_config_for(engine));
  episode.add_builtin_estimator("truth");
  episode.add_builtin_estimator("none");
  std::string driver = args.str("estimator");
  if (driver != "truth" && driver != "none") throw cli::UsageError("--estimator must be truth or none");
  episode.set_driver(driver == "truth" ? 0 : 1);
  episode.reset(seed, InitialPose::Stand, StateId::StandUp);
  const Sim& sim = episode.sim();
  std::printf("demo: seed %llu, %.2f kg, h*_walk %.3f m, friction %.2f, driver %s\n",
              static_cast<unsigned long long>(seed), sim.total_mass(), sim.stand_height(), sim.domain().friction,
              driver.c_str());
  std::printf("%7s %-10s %6s %6s | %6s %6s | %6s %6s | %6s %6s | %s\n", "t [s]", "state", "h", "h_est", "vx_cmd", "vx",
              "vy_cmd", "vy", "wz_cmd", "wz", "contacts");
  auto wall_start = std::chrono::steady_clock::now();
  double next_print = 0;
  while (sim.time() < seconds) {
    double t = sim.time();
    Command c;
    if (t >= 2) c.vx = vx;
    if (t >= 5) c.yaw_rate = 1.0;
    if (t >= 7) c.yaw_rate = 0, c.vy = 0.3;
    if (t >= 9) c.vy = 0, c.vx = 1.5;
    episode.set_command(c);
    if (episode.tick() && t >= next_print) {
      const auto& row = episode.last_row();
      const auto& est = row.estimates[episode.driver()];
      const auto& c2 = row.contacts;
      std::printf("%7.2f %-10s %6.3f %6.3f | %6.2f %6.2f | %6.2f %6.2f | %6.2f %6.2f | %d%d%d%d\n", row.time,
                  state_name(row.state), row.truth.h, est.h, row.command.vx, row.truth.vx, row.command.vy, row.truth.vy,
                  row.command.yaw_rate, row.observation.omega(2), c2[0], c2[1], c2[2], c2[3]);
      std::fflush(stdout);
      next_print += every;
    }
  }
  double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  std::printf("demo: %.2f s simulated in %.2f s wall (%.1fx real time), %d divergences\n", sim.time(), wall,
              sim.time() / wall, sim.divergences());
  return 0;
}

}  // namespace

cli::Command demo_command() {
  return {"demo",
          "Run a headless demo episode and print live telemetry.",
          "Run a headless demo episode and print live telemetry: the robot stands up,\n"
          "trots forward, turns and runs, driven by the chosen estimator.",
          {
              {"seconds", "S", "simulated duration", "12"},
              cli::seed_flag("episode seed", "1"),
              {"every", "S", "print a telemetry line every S simulated seconds", "0.25"},
              {"estimator", "NAME", "estimator that drives the policy: truth | none", "truth"},
              {"vx", "V", "forward command after the first 2 s, m/s (then it steps through a schedule)", "0.8"},
          },
          run_demo};
}

}  // namespace set::app
