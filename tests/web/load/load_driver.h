#pragma once
// A load generator for `set-inspector serve` running as a child process on loopback: MJPEG and SSE
// viewers that parse what they receive (frame stamps, telemetry samples), a command sender at a
// fixed rate, and the server's resident memory. Shared by the ctest load test
// (tests/web/load/serve_load_test.cpp) and the benchmark (tests/bench/bench_serve_load.cpp).
// Header-only; needs cpp-httplib and nlohmann-json (both come with set_web).
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

// clang-format off
#include <httplib.h>
// clang-format on

namespace set::load {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

inline double seconds_since(Clock::time_point t0, Clock::time_point t = Clock::now()) {
  return std::chrono::duration<double>(t - t0).count();
}

// A port that nothing listens on now (the kernel's pick for port 0). Another process may take it
// before the server binds: ServerProcess::start tries again then.
inline int free_port() {
  int fd = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return -1;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof a;
  int port = -1;
  if (bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
      getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0)
    port = ntohs(a.sin_port);
  close(fd);
  return port;
}

inline std::unique_ptr<httplib::Client> make_client(int port, int read_timeout_s = 10) {
  auto c = std::make_unique<httplib::Client>("127.0.0.1", port);
  c->set_connection_timeout(5, 0);
  c->set_read_timeout(read_timeout_s, 0);
  c->set_write_timeout(5, 0);
  c->set_tcp_nodelay(true);  // else Nagle + delayed ACK add 40 ms to each POST (headers and body go apart)
  return c;
}

// `set-inspector serve` as a child process: started on a free port, SIGTERM to stop. The child gets
// SIGTERM if this process dies first (PR_SET_PDEATHSIG), so a killed test leaves no server behind.
class ServerProcess {
 public:
  ServerProcess() = default;
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;
  ~ServerProcess() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }

  // Starts `binary serve --port P extra...` (stdout and stderr to log_path) and waits for
  // /api/state to answer 200. Tries another port when the server exits at once (port taken).
  // Returns "" or what went wrong.
  std::string start(const std::string& binary, const std::vector<std::string>& extra, const std::string& log_path,
                    double ready_timeout_s = 60) {
    log_path_ = log_path;
    for (int attempt = 0; attempt < 3; ++attempt) {
      port_ = free_port();
      if (port_ <= 0) return "no free port";
      std::vector<std::string> args = {binary, "serve", "--port", std::to_string(port_)};
      args.insert(args.end(), extra.begin(), extra.end());
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      pid_t parent = getpid();
      pid_t pid = fork();
      if (pid < 0) return "fork failed";
      if (pid == 0) {  // child: only async-signal-safe calls until exec
        prctl(PR_SET_PDEATHSIG, SIGTERM);
        if (getppid() != parent) _exit(126);
        int fd = open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd >= 0) {
          dup2(fd, 1);
          dup2(fd, 2);
          close(fd);
        }
        signal(SIGPIPE, SIG_DFL);
        execv(argv[0], argv.data());
        _exit(127);
      }
      pid_ = pid;
      started_ = Clock::now();
      auto client = make_client(port_, 2);
      for (auto give_up = Clock::now() + std::chrono::duration<double>(ready_timeout_s); Clock::now() < give_up;) {
        if (!alive()) break;
        auto r = client->Get("/api/state");
        if (r && r->status == 200) return "";
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
      if (alive()) return "/api/state did not answer 200 within " + std::to_string(ready_timeout_s) + " s";
      if (log().find("already answers") == std::string::npos)
        return "the server exited at start (status " + std::to_string(exit_status_) + "): " + log();
    }
    return "no free port in 3 tries";
  }

  bool alive() {
    if (pid_ <= 0) return false;
    int status = 0;
    pid_t r = waitpid(pid_, &status, WNOHANG);
    if (r == 0) return true;
    exit_status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    pid_ = -1;
    return false;
  }

  // VmRSS of the server in kB (/proc/PID/status), or -1.
  long rss_kb() const {
    std::ifstream in("/proc/" + std::to_string(pid_) + "/status");
    std::string line;
    while (std::getline(in, line))
      if (line.rfind("VmRSS:", 0) == 0) return std::atol(line.c_str() + 6);
    return -1;
  }
  // Total CPU seconds (user + system) of the server so far, from /proc/PID/stat.
  double cpu_seconds() const {
    std::ifstream in("/proc/" + std::to_string(pid_) + "/stat");
    std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    size_t close_paren = s.rfind(')');
    if (close_paren == std::string::npos) return -1;
    std::istringstream fields(s.substr(close_paren + 2));
    std::string f;
    double ut = 0, st = 0;
    for (int i = 3; fields >> f; ++i) {  // field 3 is the state
      if (i == 14) ut = std::atof(f.c_str());
      if (i == 15) {
        st = std::atof(f.c_str());
        break;
      }
    }
    return (ut + st) / static_cast<double>(sysconf(_SC_CLK_TCK));
  }

  // SIGTERM, then waits up to timeout_s (SIGKILL after). Returns the exit status (128+signal if
  // killed by one, -1 if it had to be killed); stop_ms gets the time from SIGTERM to exit.
  int stop(double timeout_s, double* stop_ms = nullptr) {
    if (pid_ <= 0) return exit_status_;
    auto t0 = Clock::now();
    kill(pid_, SIGTERM);
    while (alive() && seconds_since(t0) < timeout_s) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (stop_ms) *stop_ms = 1000 * seconds_since(t0);
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
      pid_ = -1;
      return -1;
    }
    return exit_status_;
  }

  std::string log() const {
    std::ifstream in(log_path_);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  int port() const { return port_; }
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  int port_ = -1;
  int exit_status_ = -1;
  std::string log_path_;
  Clock::time_point started_;
};

// ---- what the clients record -------------------------------------------------------------------

struct FrameStamp {
  uint64_t seq = 0;
  double sim_time = 0;  // X-Sim-Time: the scenario time of the pose the frame shows
  double wall = 0;      // s since the run's t0, when the whole part had arrived
};

struct SampleStamp {
  uint64_t seq = 0, req = 0, episode = 0;
  double t = 0, vx_cmd = 0, rtf = 0;
  double wall = 0;  // s since t0, when its message arrived
};

struct StreamStats {
  std::atomic<long> connections{0}, drops{0}, units{0}, bytes{0};  // units: frames or SSE messages
  std::atomic<long> window_units{0};  // units that arrived while the load ran (LoadReport::wall_s)
  std::atomic<long> seq_backwards{0};  // MJPEG: parts whose X-Frame-Seq went down (repeats are allowed)
  std::atomic<int> status_5xx{0}, status_other{0};                  // first status of each connection
  std::atomic<int> last_status{0};
  double max_gap_s = 0;  // longest time without a unit after the first one
};

// Parses an MJPEG stream (multipart/x-mixed-replace, a boundary after each part).
class MjpegParser {
 public:
  // Returns the stamps of the parts completed by these bytes.
  template <class OnFrame>
  void feed(const char* data, size_t n, double wall, OnFrame on_frame) {
    buf_.append(data, n);
    size_t pos = 0;
    while (true) {
      size_t head_end = buf_.find("\r\n\r\n", pos);
      if (head_end == std::string::npos) break;
      std::string_view head(buf_.data() + pos, head_end - pos);
      long length = header_number(head, "Content-Length");
      if (length < 0) {  // not a part's header (should not happen): skip it
        pos = head_end + 4;
        continue;
      }
      size_t body = head_end + 4;
      if (buf_.size() < body + static_cast<size_t>(length)) break;
      FrameStamp f;
      f.seq = static_cast<uint64_t>(header_number(head, "X-Frame-Seq"));
      f.sim_time = header_double(head, "X-Sim-Time");
      f.wall = wall;
      on_frame(f, static_cast<size_t>(length));
      pos = body + static_cast<size_t>(length);
    }
    buf_.erase(0, pos);
  }

 private:
  static std::string header(std::string_view head, const char* key) {
    std::string k = std::string(key) + ": ";
    size_t at = head.find(k);
    if (at == std::string_view::npos) return "";
    size_t end = head.find("\r\n", at);
    return std::string(head.substr(at + k.size(), end == std::string_view::npos ? std::string_view::npos
                                                                                 : end - at - k.size()));
  }
  static long header_number(std::string_view head, const char* key) {
    std::string v = header(head, key);
    return v.empty() ? -1 : std::atol(v.c_str());
  }
  static double header_double(std::string_view head, const char* key) {
    std::string v = header(head, key);
    return v.empty() ? std::nan("") : std::atof(v.c_str());
  }
  std::string buf_;
};

// Splits an SSE stream into messages; calls on_data(payload) for each "data: " message.
class SseParser {
 public:
  template <class OnData>
  void feed(const char* data, size_t n, OnData on_data) {
    buf_.append(data, n);
    size_t pos = 0;
    while (true) {
      size_t end = buf_.find("\n\n", pos);
      if (end == std::string::npos) break;
      std::string_view msg(buf_.data() + pos, end - pos);
      if (msg.rfind("data: ", 0) == 0) on_data(msg.substr(6));
      pos = end + 2;
    }
    buf_.erase(0, pos);
  }

 private:
  std::string buf_;
};

// ---- a loaded run -------------------------------------------------------------------------------

struct LoadOptions {
  int video_viewers = 8;
  int event_viewers = 8;
  double command_rate = 100;  // POST /api/command per second (0: none)
  int command_senders = 4;    // connections they are spread over
  double seconds = 60;        // how long the load runs
  double warmup_s = 5;        // RSS is taken as the baseline this long into the load
  bool keep_frames = true;    // viewer 0 keeps every frame's stamp
  bool keep_samples = true;   // event viewer 0 parses and keeps every sample
  // vx of the i-th command: distinct from its neighbours at the telemetry's 1e-4 resolution.
  static double command_vx(long i) { return 0.1 + 1e-4 * static_cast<double>(i % 2000); }
};

struct CommandRecord {
  long index = 0;
  double vx = 0;
  double sent = 0, replied = 0;  // s since t0
  int status = 0;                // 0: no answer
  bool applied = false;
  uint64_t id = 0;
  double time = -1;  // "time" of the answer: scenario time just after it applied
};

struct LoadReport {
  double wall_s = 0;
  double sim_start = 0, sim_end = 0;  // /api/state "time" when the load began and ended
  double cpu_start = 0, cpu_end = 0;  // server CPU seconds
  std::vector<std::pair<double, long>> rss_kb;  // (s since t0, VmRSS)
  long rss_warm_kb = -1, rss_end_kb = -1;
  std::vector<CommandRecord> commands;  // in the order the answers came
  CommandRecord last_command;           // sent alone after the others: must be in effect at the end
  std::vector<FrameStamp> frames;    // viewer 0
  std::vector<SampleStamp> samples;  // event viewer 0
  std::vector<std::unique_ptr<StreamStats>> video, events;
  std::vector<json> states;  // /api/state once a second
  json state_end;
  int rest_5xx = 0, rest_fail = 0;
};

// Runs the load against a started server: viewers connect first, then commands flow for
// options.seconds. Viewers stay connected when it returns (call finish() after stopping the server).
class LoadRun {
 public:
  LoadRun(ServerProcess& server, LoadOptions options) : server_(server), o_(std::move(options)) {}
  ~LoadRun() { finish(); }

  LoadReport& run() {
    t0_ = Clock::now();
    for (int i = 0; i < o_.video_viewers; ++i) {
      report_.video.push_back(std::make_unique<StreamStats>());
      threads_.emplace_back([this, i] { video_viewer(i); });
    }
    for (int i = 0; i < o_.event_viewers; ++i) {
      report_.events.push_back(std::make_unique<StreamStats>());
      threads_.emplace_back([this, i] { event_viewer(i); });
    }
    // Every viewer connected (or refused) before the clock starts.
    for (auto give_up = Clock::now() + std::chrono::seconds(20); Clock::now() < give_up;) {
      long connected = 0;
      for (auto& s : report_.video) connected += s->units > 0 || s->last_status != 0;
      for (auto& s : report_.events) connected += s->units > 0 || s->last_status != 0;
      if (connected == o_.video_viewers + o_.event_viewers) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    auto rest = make_client(server_.port());
    auto state = [&]() -> json {
      auto r = rest->Get("/api/state");
      if (!r) {
        ++report_.rest_fail;
        return {};
      }
      if (r->status >= 500) ++report_.rest_5xx;
      return r->status == 200 ? json::parse(r->body, nullptr, false) : json{};
    };
    load_start_ = Clock::now();
    in_window_ = true;
    json s0 = state();
    report_.sim_start = s0.is_object() ? s0.value("time", 0.0) : 0.0;
    report_.cpu_start = server_.cpu_seconds();
    std::thread commander;
    if (o_.command_rate > 0) commander = std::thread([this] { send_commands(); });
    bool warm_taken = false;
    while (seconds_since(load_start_) < o_.seconds && server_.alive()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
      double t = seconds_since(t0_);
      long rss = server_.rss_kb();
      report_.rss_kb.emplace_back(t, rss);
      if (!warm_taken && seconds_since(load_start_) >= o_.warmup_s) report_.rss_warm_kb = rss, warm_taken = true;
      if (report_.rss_kb.size() % 4 == 0) report_.states.push_back(state());
    }
    commands_done_ = true;
    if (commander.joinable()) commander.join();
    in_window_ = false;
    report_.wall_s = seconds_since(load_start_);
    json s1 = state();
    report_.sim_end = s1.is_object() ? s1.value("time", 0.0) : 0.0;
    report_.cpu_end = server_.cpu_seconds();
    // Let the last command reach the telemetry (rows come at 50 Hz), then read the state once more.
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    report_.state_end = state();
    report_.rss_end_kb = server_.rss_kb();
    no_reconnect_ = true;
    return report_;
  }

  // Ends the viewers (their streams end when the server stops; else they are cut here).
  void finish() {
    no_reconnect_ = true;
    stopping_ = true;
    for (auto& t : threads_)
      if (t.joinable()) t.join();
    threads_.clear();
  }

  double t(Clock::time_point when = Clock::now()) const { return seconds_since(t0_, when); }

 private:
  template <class OnBytes>
  void stream(const char* path, StreamStats& stats, OnBytes on_bytes) {
    while (!no_reconnect_ && !stopping_) {
      auto client = make_client(server_.port(), 5);
      ++stats.connections;
      bool got_data = false;
      auto r = client->Get(
          path,
          [&](const httplib::Response& res) {
            stats.last_status = res.status;
            if (res.status >= 500) ++stats.status_5xx;
            if (res.status != 200) ++stats.status_other;
            return res.status == 200;
          },
          [&](const char* data, size_t n) {
            got_data = true;
            stats.bytes += static_cast<long>(n);
            on_bytes(data, n);
            return !stopping_.load();
          });
      (void)r;
      if (no_reconnect_ || stopping_) break;
      ++stats.drops;  // the stream ended while the load was on
      if (stats.last_status != 200) std::this_thread::sleep_for(std::chrono::milliseconds(500));
      (void)got_data;
    }
  }

  void video_viewer(int i) {
    StreamStats& stats = *report_.video[i];
    MjpegParser parser;
    double last = -1;
    uint64_t last_seq = 0;
    stream("/video.mjpg", stats, [&](const char* data, size_t n) {
      double now = t();
      parser.feed(data, n, now, [&](const FrameStamp& f, size_t) {
        if (f.seq < last_seq) ++stats.seq_backwards;
        last_seq = f.seq;
        ++stats.units;
        if (in_window_) ++stats.window_units;
        if (last >= 0 && !no_reconnect_) stats.max_gap_s = std::max(stats.max_gap_s, now - last);
        last = now;
        if (i == 0 && o_.keep_frames && !no_reconnect_) {
          std::lock_guard lock(mutex_);
          report_.frames.push_back(f);
        }
      });
    });
  }

  void event_viewer(int i) {
    StreamStats& stats = *report_.events[i];
    SseParser parser;
    double last = -1;
    stream("/events", stats, [&](const char* data, size_t n) {
      parser.feed(data, n, [&](std::string_view payload) {
        double now = t();
        ++stats.units;
        if (in_window_) ++stats.window_units;
        if (last >= 0 && !no_reconnect_) stats.max_gap_s = std::max(stats.max_gap_s, now - last);
        last = now;
        if (i != 0 || !o_.keep_samples || no_reconnect_) return;
        json j = json::parse(payload, nullptr, false);
        if (!j.is_object() || !j.contains("samples")) return;
        std::lock_guard lock(mutex_);
        for (const auto& s : j["samples"]) {
          SampleStamp st;
          st.seq = s.value("seq", 0ull);
          st.req = s.value("req", 0ull);
          st.episode = s.value("episode", 0ull);
          st.t = s.value("t", 0.0);
          st.vx_cmd = s.contains("cmd") && s["cmd"].is_array() && !s["cmd"].empty() ? s["cmd"][0].get<double>() : 0;
          st.rtf = s.value("rtf", 0.0);
          st.wall = now;
          report_.samples.push_back(st);
        }
      });
    });
  }

  // Open loop, like clients that do not wait for each other: command i is due at i / rate, sent by
  // one of o_.command_senders keep-alive connections (a late one goes at once; more than 1 s behind,
  // the schedule skips ahead rather than burst).
  void send_commands() {
    std::vector<std::thread> senders;
    std::atomic<long> next_index{0};
    const auto start = Clock::now();
    const double period = 1.0 / o_.command_rate;
    std::atomic<double> skip{0};  // s the schedule skipped ahead
    for (int k = 0; k < std::max(1, o_.command_senders); ++k) {
      senders.emplace_back([&, this] {
        auto client = make_client(server_.port());
        client->set_keep_alive(true);
        while (!commands_done_) {
          long i = next_index++;
          // Jittered by up to ±period/2 (a fixed sequence), so that commands do not all fall on the
          // same phase of the 30 fps render loop (5/s would: 200 ms is six frame periods).
          double jitter = (static_cast<double>((static_cast<uint64_t>(i) * 2654435761u) % 1000) / 1000 - 0.5) * period;
          auto due = start + std::chrono::duration_cast<Clock::duration>(
                                 std::chrono::duration<double>(std::max(0.0, i * period + jitter + skip.load())));
          if (Clock::now() - due > std::chrono::seconds(1)) skip = skip.load() + seconds_since(due) - period;
          std::this_thread::sleep_until(due);
          if (commands_done_) break;
          CommandRecord c = send_command(*client, i);
          std::lock_guard lock(mutex_);
          report_.commands.push_back(c);
        }
      });
    }
    for (auto& t : senders) t.join();
    // One more, alone, once every other has been answered: the one that must be in effect at the end.
    auto client = make_client(server_.port());
    CommandRecord last = send_command(*client, next_index);
    std::lock_guard lock(mutex_);
    report_.commands.push_back(last);
    report_.last_command = last;
  }

  CommandRecord send_command(httplib::Client& client, long i) {
    CommandRecord c;
    c.index = i;
    c.vx = LoadOptions::command_vx(i);
    char body[64];
    std::snprintf(body, sizeof body, "{\"vx\": %.4f, \"vy\": 0, \"yaw_rate\": 0}", c.vx);
    c.sent = t();
    auto r = client.Post("/api/command", body, "application/json");
    c.replied = t();
    if (r) {
      c.status = r->status;
      json j = json::parse(r->body, nullptr, false);
      if (j.is_object()) {
        c.applied = j.value("applied", false);
        c.id = j.value("id", 0ull);
        c.time = j.value("time", -1.0);
      }
    }
    return c;
  }

  ServerProcess& server_;
  LoadOptions o_;
  LoadReport report_;
  Clock::time_point t0_, load_start_;
  std::vector<std::thread> threads_;
  std::atomic<bool> commands_done_{false}, no_reconnect_{false}, stopping_{false}, in_window_{false};
  std::mutex mutex_;
};

// ---- what the stamps say ------------------------------------------------------------------------

inline double percentile(std::vector<double> v, double p) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  double k = p * static_cast<double>(v.size() - 1);
  size_t lo = static_cast<size_t>(std::floor(k)), hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (k - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

// Command-to-visible latency, one value per command (s): from the POST's send time to the arrival of
// the first frame (at viewer 0) whose X-Sim-Time is at or past the command's apply time. The apply
// time is bounded from above by the reply's "time" and by the first telemetry row that carries the
// command's id in "req"; the smaller bound is used (so the latency is, if anything, overstated).
inline std::vector<double> command_to_visible(const LoadReport& r) {
  std::vector<double> out;
  for (const auto& c : r.commands) {
    if (c.status != 200 || c.id == 0) continue;
    double apply = c.time;
    auto s = std::find_if(r.samples.begin(), r.samples.end(), [&](const SampleStamp& x) { return x.req >= c.id; });
    if (s != r.samples.end() && (apply < 0 || s->t < apply)) apply = s->t;
    if (apply < 0) continue;
    auto f = std::find_if(r.frames.begin(), r.frames.end(),
                          [&](const FrameStamp& x) { return x.wall > c.sent && x.sim_time >= apply - 1e-9; });
    if (f != r.frames.end()) out.push_back(f->wall - c.sent);
  }
  return out;
}

// Frames per second received by viewer 0 between a and b (s since t0).
inline double viewer_fps(const LoadReport& r, double a, double b) {
  long n = std::count_if(r.frames.begin(), r.frames.end(), [&](const FrameStamp& f) { return f.wall >= a && f.wall < b; });
  return b > a ? static_cast<double>(n) / (b - a) : 0;
}

}  // namespace set::load
