// The dashboard's time travel. A review step: from the request (one tick back or forward) until
// the render loop (640 x 480, as serve) has published the reviewed tick's frame. A fork: how fast
// it replays (sim seconds per wall second), and what the 60 s review history holds in memory, for
// a live session with serve's default estimators, with every shipped one and with truth alone.
// Each fork replays a 20 s episode (a command, a push, a jump) to its newest tick.
// Run: build/bin/bench_time_travel --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <chrono>

#include "common/paths.h"
#include "engine/live/render/render_loop.h"
#include "engine/live/session/session.h"
#include "engine/robot/estimator_factory.h"

namespace {

using namespace std::chrono_literals;

std::unique_ptr<set::session::Session> session_with(const std::vector<std::string>& estimators) {
  const auto root = set::project_root();
  set::EngineConfig engine = set::load_engine_config(root);
  auto factory = [root](const std::string& name, const set::Episode&) -> std::unique_ptr<set::Estimator> {
    return std::move(set::make_estimator(name, root).estimator);
  };
  auto s = std::make_unique<set::session::Session>(engine, set::policy_config_for(engine), estimators,
                                                   set::session::SessionOptions{}, factory);
  s->start();
  s->wait_applied(s->pause(), 10s);
  auto run = [&](double seconds) {
    s->wait_applied(s->step(static_cast<int>(std::lround(seconds / s->policy_dt()))), 300s);
  };
  run(3);
  s->wait_applied(s->set_command(0.6, 0, 0.2), 10s);
  run(5);
  s->wait_applied(s->push(set::PushRequest{.magnitude = 0.6, .direction = {0, 1, 0}}), 10s);
  run(4);
  s->wait_applied(s->request_skill(set::Skill::Jump, std::nullopt), 10s);
  run(8);
  return s;
}

std::vector<std::string> serve_default_estimators() {
  std::vector<std::string> names;
  for (const char* n : {"truth", "none", "kf", "set", "set-tf", "mlp"})
    names.push_back(set::resolve_estimator_name(n, set::project_root()));
  return names;
}

// Alternately one tick back and one forward, each timed until its frame is out.
void BM_ReviewStep(benchmark::State& state) {
  auto s = session_with(serve_default_estimators());
  set::render::RenderLoop video(*s, set::render::RenderOptions{}, 30);
  video.add_viewer();
  video.start();
  s->review(std::nullopt, 0);
  int direction = -1;
  for (auto _ : state) {
    const double t = s->review(std::nullopt, direction).time;
    for (auto f = video.frames().latest(); !f || f->sim_time != t; f = video.frames().latest())
      video.frames().wait_newer(f ? f->seq : 0, 100ms);
    direction = -direction;
  }
  video.stop();
  s->stop();
}
BENCHMARK(BM_ReviewStep)->Unit(benchmark::kMillisecond)->Iterations(20)->UseRealTime();

void fork_replay(benchmark::State& state, const std::vector<std::string>& estimators) {
  auto s = session_with(estimators);
  const double until = s->review_span().to;
  double replayed = 0, wall = 0;
  bool identical = true;
  for (auto _ : state) {
    s->fork(until);
    set::session::ForkProgress p;
    while (!(p = s->fork_progress()).finished || p.active) s->wait_pose(s->status().pose_seq, 10ms);
    replayed += p.replayed;
    wall += p.wall_seconds;
    identical = identical && p.identical;
    s->wait_applied(s->pause(), 10s);
  }
  state.counters["sim_s_per_wall_s"] = replayed / wall;
  state.counters["identical"] = identical ? 1 : 0;
  state.counters["estimators"] = static_cast<double>(s->estimator_names().size());
  state.counters["history_MB"] = static_cast<double>(s->history().capacity() * s->history().entry_bytes()) / 1e6;
  s->stop();
}

// serve's default --estimators: truth, none, kf, set, set-tf, mlp (the bare kinds: their all variant).
void BM_ForkReplayServeDefault(benchmark::State& state) { fork_replay(state, serve_default_estimators()); }
BENCHMARK(BM_ForkReplayServeDefault)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

void BM_ForkReplayAllShippedEstimators(benchmark::State& state) {
  std::vector<std::string> names = set::available_estimators(set::project_root());
  fork_replay(state, names);
}
BENCHMARK(BM_ForkReplayAllShippedEstimators)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

void BM_ForkReplayTruthOnly(benchmark::State& state) { fork_replay(state, {"truth"}); }
BENCHMARK(BM_ForkReplayTruthOnly)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
