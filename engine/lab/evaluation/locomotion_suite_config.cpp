#include "engine/lab/evaluation/locomotion_suite_config.h"

#include "common/config_once.h"
#include "common/config_reader.h"

namespace set {

namespace {

Command command_of(const std::array<double, 3>& v) {
  Command c;
  c.vx = v[0];
  c.vy = v[1];
  c.yaw_rate = v[2];
  return c;
}

std::vector<Command> commands(ConfigReader& r, const std::string& key) {
  std::vector<Command> out;
  for (const auto& v : r.number_rows<3>(key, -5, 5)) out.push_back(command_of(v));
  return out;
}

}  // namespace

LocomotionSuiteConfig load_locomotion_suite_config(const std::filesystem::path& file) {
  return ConfigReader::load_into<LocomotionSuiteConfig>(file, [](ConfigReader& r, LocomotionSuiteConfig& c) {
    r.read_section("tracking", c.tracking, [](ConfigReader& t, LocomotionSuiteConfig::Tracking& x) {
      t.read("seconds", x.seconds, 0.1, 600);
      t.read("settle", x.settle, 0, 600);
      t.read("trials_per_seed", x.trials_per_seed, 1, 100000);
      x.vx = commands(t, "vx");
      x.vy = commands(t, "vy");
      x.fast = command_of(t.numbers<3>("fast", -5, 5));
      x.yaw_rate = commands(t, "yaw_rate");
    });
    r.read_section("episodes", c.episodes, [](ConfigReader& e, LocomotionSuiteConfig::Episodes& x) {
      e.read("seconds", x.seconds, 0.1, 3600);
      x.hold_seconds = e.interval("hold_seconds", 0.01, 600);
      e.read("settle", x.settle, 0, 600);
    });
    r.read_section("pushes", c.pushes, [](ConfigReader& p, LocomotionSuiteConfig::Pushes& x) {
      x.dv = p.number_rows<3>("dv", -10, 10);
      x.vx = p.interval("vx", -5, 5);
      x.vy = p.interval("vy", -5, 5);
      x.yaw_rate = p.interval("yaw_rate", -5, 5);
      x.at = p.interval("at", 0, 600);
      p.read("duration", x.duration, 0.001, 10);
      p.read("survive", x.survive, 0, 600);
    });
    r.read_section("falls", c.falls, [](ConfigReader& f, LocomotionSuiteConfig::Falls& x) {
      x.vx = f.interval("vx", -5, 5);
      x.at = f.interval("at", 0, 600);
      x.dv = f.interval("dv", 0, 20);
      x.roll_torque = f.interval("roll_torque", 0, 500);
      f.read("duration", x.duration, 0.001, 10);
      f.read("watch", x.watch, 0, 600);
    });
    r.read_section("bars", c.bars, [](ConfigReader& b, LocomotionSuiteConfig::Bars& x) {
      b.read("vx_rmse", x.vx_rmse, 0, 10);
      b.read("vy_rmse", x.vy_rmse, 0, 10);
      b.read("yaw_rate_rmse", x.yaw_rate_rmse, 0, 10);
      b.read("tracking_falls", x.tracking_falls, 0, 100000);
      b.read("episode_falls", x.episode_falls, 0, 100000);
      b.read("pushes_survived", x.pushes_survived, 0, 1);
      b.read("stood_after_falls", x.stood_after_falls, 0, 1);
      b.read("false_resets", x.false_resets, 0, 100000);
    });
  });
}

const LocomotionSuiteConfig& locomotion_suite_config(const std::filesystem::path& root) {
  return config_once(root / "configs" / "evaluation" / "locomotion.json", &load_locomotion_suite_config);
}

}  // namespace set
