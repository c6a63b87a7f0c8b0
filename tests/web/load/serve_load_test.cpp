// Load test of `set-inspector serve` on loopback (ctest Web.ServeLoad), bounded in time:
// 8 viewers (MJPEG + SSE each) and 100 commands/s for SET_LOAD_SECONDS (default 60) seconds.
// Asserts: no 5xx anywhere; every command answered 200 and applied; the command in effect in
// every telemetry row is the last command applied before it (by the request id the row carries),
// and the last one sent is the one in effect at the end; every viewer kept receiving; the server's
// RSS at the end is within SET_LOAD_RSS_MB (default 50) MB of its RSS after warm-up; SIGTERM stops
// it. The real-time factor, fps and latency are printed, not asserted (tests/bench/bench_serve_load).
//   test_serve_load BUILD/bin/set-inspector [LOG_DIR]
#include <cstdio>
#include <cstdlib>
#include <string>

#include "tests/web/load/load_driver.h"

namespace {

int failures = 0;
bool check(bool ok, const std::string& what) {
  std::printf("%s %s\n", ok ? "ok  " : "FAIL", what.c_str());
  std::fflush(stdout);
  if (!ok) ++failures;
  return ok;
}

double env_number(const char* name, double fallback, double lo, double hi) {
  const char* v = std::getenv(name);
  if (!v || !*v) return fallback;
  char* end = nullptr;
  double x = std::strtod(v, &end);
  if (end == v || *end || !(x >= lo && x <= hi)) {
    std::fprintf(stderr, "%s=%s: must be a number in [%g, %g]\n", name, v, lo, hi);
    std::exit(2);
  }
  return x;
}

std::string fmt(const char* f, double a, double b = 0, double c = 0, double d = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c, d);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace set::load;
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s SET_INSPECTOR_BINARY [LOG_DIR]\n", argv[0]);
    return 2;
  }
  signal(SIGPIPE, SIG_IGN);
  const std::string binary = argv[1];
  const std::string log_dir = argc > 2 ? argv[2] : ".";
  LoadOptions o;
  o.seconds = env_number("SET_LOAD_SECONDS", 60, 5, 3600);
  o.warmup_s = std::min(5.0, o.seconds / 4);
  const double rss_margin_mb = env_number("SET_LOAD_RSS_MB", 50, 1, 10000);
  std::printf("load: %d MJPEG + %d SSE viewers, %.0f commands/s for %.0f s against %s\n", o.video_viewers,
              o.event_viewers, o.command_rate, o.seconds, binary.c_str());

  ServerProcess server;
  std::string log = log_dir + "/serve_load_server.log";
  std::string started = server.start(binary, {}, log);
  if (!check(started.empty(), "server starts and /api/state answers 200" + (started.empty() ? "" : ": " + started)))
    return 1;
  std::printf("load: server pid %d on port %d, RSS %ld kB at start\n", server.pid(), server.port(), server.rss_kb());

  LoadRun run(server, o);
  LoadReport& r = run.run();
  double stop_ms = 0;
  bool was_alive = server.alive();
  int status = server.stop(20, &stop_ms);  // with every stream still open
  run.finish();

  // ---- the server lived, answered, and stopped
  check(was_alive, "the server ran through the load");
  check(status == 0, fmt("SIGTERM with %.0f streams open stops it, status 0 (in %.0f ms; target 2000 ms)",
                         o.video_viewers + o.event_viewers, stop_ms, 0) +
                         (status == 0 ? "" : " (status " + std::to_string(status) + ")"));
  if (stop_ms > 2000) std::printf("WARN stop took %.0f ms, over the 2 s target\n", stop_ms);

  // ---- no 5xx, every stream stayed up and kept receiving
  int stream_5xx = 0, refused = 0;
  long drops = 0, backwards = 0;
  double min_fps = 1e9, min_mps = 1e9, max_gap = 0;
  for (auto& s : r.video) {
    stream_5xx += s->status_5xx, refused += s->status_other, drops += s->drops;
    min_fps = std::min(min_fps, s->window_units / r.wall_s);
    backwards += s->seq_backwards;
    max_gap = std::max(max_gap, s->max_gap_s);
  }
  for (auto& s : r.events) {
    stream_5xx += s->status_5xx, refused += s->status_other, drops += s->drops;
    min_mps = std::min(min_mps, s->window_units / r.wall_s);
    max_gap = std::max(max_gap, s->max_gap_s);
  }
  int post_5xx = 0, post_other = 0, unanswered = 0, late = 0;
  for (const auto& c : r.commands) {
    if (c.status == 0) ++unanswered;
    else if (c.status >= 500) ++post_5xx;
    else if (c.status != 200) ++post_other;
    else if (!c.applied) ++late;  // queued, not applied within the route's 250 ms wait: checked below
  }
  check(stream_5xx + post_5xx + r.rest_5xx == 0,
        fmt("no 5xx (streams %.0f, commands %.0f, /api/state %.0f)", stream_5xx, post_5xx, r.rest_5xx));
  check(refused == 0 && drops == 0, fmt("every stream stayed connected (refused %.0f, dropped %.0f)", refused, drops));
  check(min_fps >= 2, fmt("every MJPEG viewer kept receiving: at least %.1f frames/s each (hang guard: 2)", min_fps));
  check(min_mps >= 5, fmt("every SSE viewer kept receiving: at least %.1f messages/s each (hang guard: 5)", min_mps));
  check(backwards == 0, fmt("X-Frame-Seq never goes down in any MJPEG stream (%.0f times)", backwards));
  check(max_gap < 5, fmt("longest gap in any stream %.2f s (hang guard: 5 s)", max_gap));

  // ---- every command applied, in order, and the last one is in effect
  const size_t n = r.commands.size();
  double rate = n / r.wall_s;
  check(rate >= 0.9 * o.command_rate, fmt("%.0f commands sent, %.1f/s (target %.0f/s)", n, rate, o.command_rate));
  check(unanswered + post_other == 0,
        fmt("every command answered 200 (unanswered %.0f, other status %.0f); %.0f answered before they applied "
            "(250 ms wait)", unanswered, post_other, late));
  std::vector<uint64_t> ids;
  for (const auto& c : r.commands) ids.push_back(c.id);
  std::sort(ids.begin(), ids.end());
  bool contiguous = !ids.empty() && ids.front() > 0;
  for (size_t i = 1; i < ids.size(); ++i) contiguous &= ids[i] == ids[i - 1] + 1;
  check(contiguous, fmt("request ids %.0f..%.0f are contiguous: every command reached the queue once",
                        ids.empty() ? 0.0 : static_cast<double>(ids.front()),
                        ids.empty() ? 0.0 : static_cast<double>(ids.back())));
  std::map<uint64_t, double> vx_by_id;
  for (const auto& c : r.commands)
    if (c.id) vx_by_id[c.id] = c.vx;
  if (n > 0 && r.state_end.is_object()) {
    // Requests apply in queue order, so applied_request >= the last id means every one applied.
    const CommandRecord& last = r.last_command;
    double vx_end = r.state_end["command"].value("vx", -1.0);
    uint64_t applied = r.state_end.value("applied_request", 0ull);
    check(applied >= ids.back(), fmt("every command applied: applied_request %.0f >= the highest id %.0f",
                                     static_cast<double>(applied), static_cast<double>(ids.back())));
    check(last.id == ids.back() && std::abs(vx_end - last.vx) < 1e-9,
          fmt("the last command sent (vx %.4f, id %.0f) is the one in effect (vx %.4f)", last.vx,
              static_cast<double>(last.id), vx_end));
  } else {
    check(false, "the final /api/state answered");
  }
  // Telemetry rows carry the id of the last request applied before them ("req") and the command in
  // effect ("cmd", rounded to 1e-4): they must agree with what was sent under that id.
  long rows = 0, mismatches = 0, last_req = 0;
  std::string first_mismatch;
  uint64_t first_id = vx_by_id.empty() ? 0 : vx_by_id.begin()->first;
  for (const auto& s : r.samples) {
    if (first_id == 0 || s.req < first_id) continue;
    auto it = vx_by_id.upper_bound(s.req);
    if (it == vx_by_id.begin()) continue;
    --it;
    ++rows;
    last_req = std::max<long>(last_req, static_cast<long>(s.req));
    if (std::abs(s.vx_cmd - std::round(it->second * 1e4) / 1e4) > 5e-5) {
      if (!mismatches++)
        first_mismatch = fmt(" (first: row t %.3f, req %.0f, cmd vx %.4f, sent %.4f)", s.t, static_cast<double>(s.req),
                             s.vx_cmd, it->second);
    }
  }
  check(rows > 0.5 * 50 * r.wall_s * 0.5, fmt("telemetry rows with the commands: %.0f", rows));
  check(mismatches == 0, fmt("every row's command is the one its req id says (%.0f mismatches)", mismatches) +
                             first_mismatch);
  if (n > 0)
    check(static_cast<uint64_t>(last_req) >= r.last_command.id,
          fmt("the telemetry shows the last command's id (%.0f >= %.0f)", last_req,
              static_cast<double>(r.last_command.id)));

  // ---- memory flat
  double grown_mb = (r.rss_end_kb - r.rss_warm_kb) / 1024.0;
  long rss_max = 0;
  for (auto& [t, kb] : r.rss_kb) rss_max = std::max(rss_max, kb);
  check(r.rss_warm_kb > 0 && r.rss_end_kb > 0 && grown_mb <= rss_margin_mb,
        fmt("RSS flat: %.1f MB after warm-up, %.1f MB at the end (%+.1f MB; limit +%.0f MB)", r.rss_warm_kb / 1024.0,
            r.rss_end_kb / 1024.0, grown_mb, rss_margin_mb) +
            fmt(", peak %.1f MB", rss_max / 1024.0));

  // ---- reported, not asserted
  double sim = r.sim_end - r.sim_start;
  check(sim > 0, fmt("the sim kept running: %.1f s of sim time in %.1f s", sim, r.wall_s));
  double rtf_min = 1e9;
  for (const auto& s : r.samples)
    if (s.wall > o.warmup_s) rtf_min = std::min(rtf_min, s.rtf);
  auto lat = command_to_visible(r);
  double video_fps = 0;
  for (auto& s : r.video) video_fps += s->window_units / r.wall_s;
  std::printf("report: real-time factor under load %.3f (sim %.2f s / wall %.2f s; lowest 0.5 s window %.2f)\n",
              sim / r.wall_s, sim, r.wall_s, rtf_min);
  std::printf("report: video %.1f frames/s per viewer (mean of %d), SSE %.1f messages/s (lowest)\n",
              video_fps / o.video_viewers, o.video_viewers, min_mps);
  std::printf("report: command-to-visible latency median %.0f ms, p95 %.0f ms (%zu commands)\n",
              1000 * percentile(lat, 0.5), 1000 * percentile(lat, 0.95), lat.size());
  std::printf("report: server CPU %.2f cores over the load\n", (r.cpu_end - r.cpu_start) / r.wall_s);
  std::printf("%s: %d check(s) failed\n", failures ? "FAILED" : "PASSED", failures);
  if (failures) std::printf("server log: %s\n", log.c_str());
  return failures ? 1 : 0;
}
