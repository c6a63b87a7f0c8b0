// The web inspector under load (built, never run as a test): starts `set-inspector serve` (every
// estimator it can load, 640x480 video by default) on a free loopback port and measures, in three
// phases on the same server:
//   idle   no viewer, no command                       -> real-time factor, server CPU
//   one    1 MJPEG + 1 SSE viewer, 5 commands/s        -> fps to one viewer, command-to-visible latency
//   load   8 MJPEG + 8 SSE viewers, 100 commands/s     -> real-time factor under load, fps, latency
// Real-time factor = sim time advanced / wall time (and the lowest 0.5 s window the server reports).
// Command-to-visible latency = POST /api/command sent -> first MJPEG frame (at viewer 0) whose
// X-Sim-Time is at or past the command's apply time (the reply's "time" or the first telemetry row
// whose "req" carries the command's id, whichever is earlier). Reported, never asserted.
//   build/bin/bench_serve_load [--binary PATH] [--idle S] [--one S] [--seconds S] [--viewers N]
//                              [--rate R] [-- SERVE FLAGS...]
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "tests/bench/bench_flags.h"
#include "tests/web/load/load_driver.h"

namespace {

using namespace set::load;

struct Phase {
  const char* name;
  int viewers;
  double rate, seconds;
};

std::string sibling(const char* name) {
  char self[4096];
  ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) return name;
  self[n] = 0;
  std::string dir(self);
  return dir.substr(0, dir.rfind('/') + 1) + name;
}

void print_phase(const Phase& p, ServerProcess& server, const LoadReport& r) {
  double sim = r.sim_end - r.sim_start;
  double rtf_min = 1e9;
  std::vector<double> windows;  // the server's real-time factor over its 0.5 s windows
  for (const auto& s : r.samples)
    if (s.wall > r.samples.front().wall + 1.0) rtf_min = std::min(rtf_min, s.rtf), windows.push_back(s.rtf);
  double fps = 0, mps = 0;
  for (auto& v : r.video) fps += v->window_units / r.wall_s;
  for (auto& e : r.events) mps += e->window_units / r.wall_s;
  int bad = 0, not_applied = 0;
  for (const auto& c : r.commands) bad += c.status != 200, not_applied += c.status == 200 && !c.applied;
  std::vector<double> post_ms;
  for (const auto& c : r.commands) post_ms.push_back(1000 * (c.replied - c.sent));
  auto lat = command_to_visible(r);
  std::printf("\n== %s: %d MJPEG + %d SSE viewer(s), %.0f commands/s, %.1f s\n", p.name, p.viewers, p.viewers, p.rate,
              r.wall_s);
  std::printf("  real-time factor      %.3f  (sim %.2f s in %.2f s wall%s)\n", sim / r.wall_s, sim, r.wall_s,
              windows.empty() ? "" : (", 0.5 s windows: median " + std::to_string(percentile(windows, 0.5)).substr(0, 5) +
                                      ", lowest " + std::to_string(rtf_min).substr(0, 5)).c_str());
  std::printf("  server CPU            %.2f cores, RSS %.1f MB\n", (r.cpu_end - r.cpu_start) / r.wall_s,
              server.rss_kb() / 1024.0);
  if (p.viewers > 0) {
    std::printf("  video                 %.1f frames/s per viewer (viewer 0: %.1f)\n", fps / p.viewers,
                viewer_fps(r, r.frames.empty() ? 0 : r.frames.front().wall, r.frames.empty() ? 0 : r.frames.back().wall));
    std::printf("  SSE                   %.1f messages/s per viewer\n", mps / p.viewers);
  }
  if (!r.commands.empty()) {
    std::printf("  commands              %zu sent (%.1f/s), %d not 200, %d answered before they applied (250 ms); POST %.1f ms median, %.1f ms p95\n",
                r.commands.size(), r.commands.size() / r.wall_s, bad, not_applied, percentile(post_ms, 0.5),
                percentile(post_ms, 0.95));
    if (!lat.empty())
      std::printf("  command-to-visible    median %.0f ms, p95 %.0f ms, max %.0f ms (%zu commands)\n",
                  1000 * percentile(lat, 0.5), 1000 * percentile(lat, 0.95), 1000 * percentile(lat, 1.0), lat.size());
  }
}

}  // namespace

int main(int argc, char** argv) {
  signal(SIGPIPE, SIG_IGN);
  std::string binary = sibling("set-inspector");
  double idle = 10, one = 10, seconds = 30, rate = 100;
  int viewers = 8;
  std::vector<std::string> serve_flags;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&] { return set::bench::flag_value(argc, argv, i, ""); };
    if (a == "--binary") binary = value();
    else if (a == "--idle") idle = std::stod(value());
    else if (a == "--one") one = std::stod(value());
    else if (a == "--seconds") seconds = std::stod(value());
    else if (a == "--viewers") viewers = std::stoi(value());
    else if (a == "--rate") rate = std::stod(value());
    else if (a == "--") {
      serve_flags.assign(argv + i + 1, argv + argc);
      break;
    } else {
      std::printf("usage: %s [--binary PATH] [--idle S] [--one S] [--seconds S] [--viewers N] [--rate R] [-- SERVE FLAGS]\n",
                  argv[0]);
      return a == "--help" || a == "-h" ? 0 : 2;
    }
  }
  ServerProcess server;
  std::string err = server.start(binary, serve_flags, "/tmp/bench_serve_load.log");
  if (!err.empty()) {
    std::fprintf(stderr, "bench_serve_load: %s\n", err.c_str());
    return 1;
  }
  std::string log = server.log();
  std::printf("bench_serve_load: %s serve on port %d (%d cores online)\n", binary.c_str(), server.port(),
              static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN)));
  for (size_t a = 0, b; (b = log.find('\n', a)) != std::string::npos; a = b + 1)
    if (log.compare(a, 12, "serve: http:") == 0 || log.compare(a, 17, "serve: not loaded") == 0)
      std::printf("  %s\n", log.substr(a, b - a).c_str());
  {
    auto c = make_client(server.port());
    auto r = c->Get("/api/state");
    if (r && r->status == 200) {
      json s = json::parse(r->body);
      std::printf("  video %dx%d, estimators running every tick: %s\n", s["video"].value("width", 0),
                  s["video"].value("height", 0), s["estimators"].dump().c_str());
    }
  }
  std::vector<Phase> phases = {{"idle", 0, 0, idle}, {"one", 1, 5, one}, {"load", viewers, rate, seconds}};
  for (const Phase& p : phases) {
    if (p.seconds <= 0) continue;
    LoadOptions o;
    o.video_viewers = o.event_viewers = p.viewers;
    o.command_rate = p.rate;
    o.seconds = p.seconds;
    o.warmup_s = std::min(5.0, p.seconds / 4);
    LoadRun run(server, o);
    LoadReport& r = run.run();
    run.finish();
    print_phase(p, server, r);
    std::fflush(stdout);
    std::this_thread::sleep_for(std::chrono::seconds(1));
  }
  double stop_ms = 0;
  int status = server.stop(20, &stop_ms);
  std::printf("\nserver stopped by SIGTERM in %.0f ms (status %d)\n", stop_ms, status);
  return 0;
}
