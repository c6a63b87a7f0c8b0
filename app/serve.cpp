// set-inspector serve: the live sim, the renderer and the web server, until SIGINT/SIGTERM.
#include <pthread.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "app/cli.h"
#include "app/commands.h"
#include "app/policy_flag.h"
#include "common/paths.h"
#include "common/text.h"
#include "engine/live/render/render_loop.h"
#include "engine/live/session/session.h"
#include "engine/live/video/last_seconds_saver.h"
#include "engine/policy/skill_table.h"
#include "engine/robot/estimator_factory.h"
#include "engine/scenario/scenario.h"
#include "estimator/registry/registry.h"
#include "web/server.h"

namespace set::app {

namespace {

// kf and the learned estimators (with their weight files) from engine/robot/estimator_factory.h; one that
// cannot be made is left out with a note, and the session lists it as missing.
session::Session::EstimatorFactory learned_estimators(const std::filesystem::path& root,
                                                      std::vector<std::string>& notes) {
  return [root, &notes](const std::string& name, const Episode&) -> std::unique_ptr<Estimator> {
    try {
      MadeEstimator made = make_estimator(name, root);
      for (const auto& n : made.notes) notes.push_back(name + ": " + n);
      return std::move(made.estimator);
    } catch (const std::exception& e) {
      notes.push_back(name + ": " + e.what());
      return nullptr;
    }
  };
}

// The estimators the live session runs (each one every 50 Hz tick: 0.5 ms a SET). "all": every
// variant with weights; otherwise the listed names, bare kinds resolved; by default (the flag not
// given) also the learned policies' own (set:rl-walk, ...) that have weights, so the policy menu's
// policies can be driven by them. The driver always runs.
std::vector<std::string> wanted_estimators(const std::filesystem::path& root, const std::string& list, bool given,
                                           const std::string& driver) {
  std::vector<std::string> names;
  auto add = [&](const std::string& n) {
    if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
  };
  if (list == "all")
    for (const auto& n : available_estimators(root)) add(n);
  else
    for (const auto& n : cli::split_list(list, "--estimators")) add(resolve_estimator_name(n, root));
  const auto& learned = policy_variants();
  if (!given)
    for (const auto& n : available_estimators(root))
      if (std::find(learned.begin(), learned.end(), parse_estimator_name(n).task) != learned.end()) add(n);
  add(driver);
  return names;
}

}  // namespace

namespace {

int run_serve(const cli::Args& args) {
  web::ServerOptions server_options;
  server_options.host = args.str("host");
  args.read("port", server_options.port, 1, 65535);
  args.read("max-viewers", server_options.max_stream_clients, 1, 256);
  server_options.static_dir = default_root() / "web" / "static";
  server_options.uplot_dir = default_root() / "node_modules" / "uplot" / "dist";
  if (args.has("recordings") && !args.str("recordings").empty()) server_options.recording_dir = args.str("recordings");
  args.read("save-nice", server_options.save_nice, 0, 19);
  if (args.has("reports") && !args.str("reports").empty())
    server_options.reports_dir = std::filesystem::absolute(args.str("reports"));
  render::RenderOptions render_options;
  args.read("width", render_options.width, 16, 1920);
  args.read("height", render_options.height, 16, 1080);
  if (render_options.width % 2 || render_options.height % 2) throw cli::UsageError("--width and --height must be even");
  double fps = args.number("fps", 1, 60);
  render_options.shadows = args.on("shadows");
  session::SessionOptions session_options;
  args.read("seed", session_options.seed, 0, 1LL << 53);
  session_options.driver = resolve_estimator_name(args.str("estimator"), default_root());
  args.read("speed", session_options.speed, Limits::kSpeedMin, Limits::kSpeedMax);
  nlohmann::json scenario;
  if (args.has("scenario") && !args.str("scenario").empty()) {
    const auto file = resolve_scenario(args.str("scenario"), default_root());
    if (!std::ifstream(file)) throw cli::UsageError("--scenario: cannot read " + file.string());
    // A template's ranges are drawn from its own seed, as record does; errors name the file and key.
    scenario = read_scenario_json(file);
  }

  EngineConfig engine = load_engine_config(default_root());
  const PolicyConfig model = policy_config_for(engine);
  PolicyConfig policy = model;
  session_options.policy = apply_policy_flag(args, default_root(), policy);

  // Refuse early, before the sim starts, if another server answers on the port.
  if (web::port_answers(server_options.host, server_options.port))
    throw std::runtime_error("port " + std::to_string(server_options.port) + " on " + server_options.host +
                             " already answers: another server runs there (choose one with --port)");

  // Threads started from here on inherit this mask: SIGINT/SIGTERM arrive only in sigtimedwait below.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  std::vector<std::string> estimator_notes;
  session::Session live(
      engine, policy,
      wanted_estimators(default_root(), args.str("estimators"), args.given("estimators"), session_options.driver),
      session_options, learned_estimators(default_root(), estimator_notes));
  // The dashboard's policy menu: the model-based controller and every shipped learned policy.
  std::vector<std::string> policy_notes;
  std::vector<std::pair<std::string, PolicyConfig>> menu = {{"model", model}};
  for (auto& p : shipped_policies(default_root(), model, policy_notes)) menu.push_back(std::move(p));
  for (const auto& [name, config] : menu)
    if (name != session_options.policy) live.add_policy(name, config);
  if (!scenario.is_null()) live.load_scenario(scenario);  // throws with the key at fault
  render::RenderLoop video(live, render_options, fps);
  web::Server server(live, &video, server_options);
  int port = server.bind();
  live.start();
  video.start();
  server.start();

  std::printf("serve: http://%s:%d/  (policy %s, driver %s, estimators %s)\n", server_options.host.c_str(), port,
              session_options.policy.c_str(), live.status().driver.c_str(), join(live.estimator_names()).c_str());
  if (!live.missing_estimators().empty())
    std::printf("serve: not loaded (no weights or not built yet): %s\n", join(live.missing_estimators()).c_str());
  for (const auto& n : estimator_notes) std::printf("serve: note: %s\n", n.c_str());
  for (const auto& n : policy_notes) std::printf("serve: note: %s\n", n.c_str());
  std::printf("serve: policies: %s\n", join(live.policy_names()).c_str());
  std::vector<std::string> have, lack;
  for (Skill s : all_skills())
    (live.skill_available(s) ? have : lack).push_back(skill_name(s));
  std::printf("serve: skills: %s%s\n", have.empty() ? "none" : join(have).c_str(),
              lack.empty() ? "" : ("  (not in this policy; their buttons are disabled: " + join(lack) + ")").c_str());
  if (!server.uplot_available())
    std::printf("serve: uPlot not installed (npm ci): the dashboard falls back to simple canvas plots\n");
  for (int i = 0; i < 100 && !video.ready(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  if (!video.failure().empty()) std::printf("serve: no video: %s\n", video.failure().c_str());
  std::fflush(stdout);

  siginfo_t info;
  timespec tick{0, 200'000'000};
  while (sigtimedwait(&stop_signals, &info, &tick) < 0) {
  }
  auto t0 = std::chrono::steady_clock::now();
  std::printf("serve: %s, stopping\n", info.si_signo == SIGINT ? "SIGINT" : "SIGTERM");
  std::fflush(stdout);
  server.stop();
  video.stop();
  live.stop();
  std::printf("serve: stopped in %.0f ms\n",
              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  return 0;
}

}  // namespace

cli::Command serve_command() {
  return {
      "serve",
      "Start the web inspector: live sim, video, plots, controls.",
      "Start the web inspector: the robot runs live in real time; open the printed URL for\n"
      "video, estimated-vs-true plots and controls. Stops on Ctrl-C or SIGTERM.",
      {
          {"host", "ADDR", "address to bind (127.0.0.1: this machine only; docs/dashboard.md shows an SSH tunnel)",
           "127.0.0.1"},
          {"port", "N", "TCP port", "8080"},
          {"scenario", "FILE",
           "play this scenario file (seed and timed events) from the start; a bare name such as walk means "
           "configs/scenarios/walk.json",
           ""},
          cli::seed_flag("episode seed", "1"),
          policy_flag(),
          {"estimator", "NAME", "estimator that drives the policy at start", "truth"},
          {"estimators", "LIST",
           "estimators the session runs beside the driver, comma-separated (bare set, set-tf, mlp: their all variant); "
           "all = every variant with weights; by default also the learned policies' own (set:rl-walk, mlp:rl-walk) "
           "where their weights ship",
           join(listed_kind_names(), ",")},
          {"speed", "X", "sim speed factor, 0.1 to 2", "1"},
          {"width", "PX", "video width", "640"},
          {"height", "PX", "video height", "480"},
          {"fps", "N", "most video frames per second", "30"},
          {"shadows", "", "render shadows (about 2x the software-rendering cost: ~35 vs ~17 ms a frame at 640x480)",
           ""},
          {"max-viewers", "N", "stream clients of each kind (video, telemetry); 503 beyond", "16"},
          {"recordings", "DIR", "folder for the record button's MP4s (default: a temporary folder removed at exit)",
           ""},
          {"save-nice", "N", "CPU niceness added to \"save the last 20 s\" (its render thread and ffmpeg), 0 to 19",
           std::to_string(video::LastSecondsOptions{}.nice)},
          {"reports", "DIR",
           "the dashboard's report tab: the folder `eval --suite paper --out DIR` wrote, or a folder of such folders "
           "(the newest report.md is shown)",
           ""},
      },
      run_serve};
}

}  // namespace set::app
