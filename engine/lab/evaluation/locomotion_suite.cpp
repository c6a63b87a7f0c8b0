#include "engine/lab/evaluation/locomotion_suite.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <sstream>

#include "common/random.h"

namespace set {

namespace {

class Progress {
 public:
  Progress(bool enabled, const std::string& label, int total) : enabled_(enabled), label_(label), total_(total) { draw(); }
  void step() {
    std::lock_guard<std::mutex> lock(mutex_);
    ++done_;
    draw();
  }
  ~Progress() {
    if (enabled_) std::fprintf(stderr, "\n");
  }

 private:
  void draw() {
    if (!enabled_) return;
    int width = 30, filled = total_ ? width * done_ / total_ : width;
    std::fprintf(stderr, "\r%-28s [%s%s] %d/%d", label_.c_str(), std::string(filled, '#').c_str(),
                 std::string(width - filled, '.').c_str(), done_, total_);
    std::fflush(stderr);
  }
  bool enabled_;
  std::string label_;
  int total_, done_ = 0;
  std::mutex mutex_;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

LocomotionSuiteResult run_locomotion_suite(const TrialSetup& setup, const LocomotionSuiteOptions& options) {
  LocomotionSuiteResult r;
  r.estimator = setup.estimator;
  const int per_command = std::max(1, options.trials / 10);
  const std::string tag = " (" + setup.estimator + ")";

  // Velocity tracking: each command held 11 s; RMSE after the first second.
  struct Case {
    Command command;
    int group;  // 0: |v| ≤ 1.5 forward/lateral, 1: vx = 2.0, 2: yaw rate
  };
  std::vector<Case> cases;
  for (double vx : {-1.0, -0.5, 0.0, 0.5, 1.0, 1.5}) cases.push_back({{vx, 0, 0}, 0});
  for (double vy : {-0.5, -0.25, 0.25, 0.5}) cases.push_back({{0.3, vy, 0}, 0});
  cases.push_back({{2.0, 0, 0}, 1});
  for (double wz : {-2.0, -1.0, 1.0, 2.0}) cases.push_back({{0.3, 0, wz}, 2});
  const int n_tracking = static_cast<int>(cases.size()) * per_command;
  std::vector<TrackingResult> tracking(n_tracking);
  {
    Progress bar(options.progress, "tracking" + tag, n_tracking);
    parallel_for(n_tracking, options.threads, [&](int i) {
      tracking[i] = run_tracking_trial(setup, cases[i / per_command].command, derive_seed("eval-tracking", options.seed, i));
      bar.step();
    });
  }
  std::vector<double> vx_rmse, vy_rmse, yaw_rmse, vx2;
  for (int i = 0; i < n_tracking; ++i) {
    const Case& c = cases[i / per_command];
    r.tracking_falls += tracking[i].fell;
    if (c.group == 0) {
      if (c.command.vy == 0) vx_rmse.push_back(tracking[i].rmse_vx);
      else vy_rmse.push_back(tracking[i].rmse_vy);
    } else if (c.group == 1) {
      vx2.push_back(tracking[i].rmse_vx);
    } else {
      yaw_rmse.push_back(tracking[i].rmse_yaw);
    }
  }
  r.tracking_trials = n_tracking;
  r.rmse_vx = median(vx_rmse);
  r.rmse_vx_max = vx_rmse.empty() ? 0 : *std::max_element(vx_rmse.begin(), vx_rmse.end());
  r.rmse_vy = median(vy_rmse);
  r.rmse_vx_at_2 = median(vx2);
  r.rmse_yaw = median(yaw_rmse);

  // Randomized 20 s episodes.
  std::vector<EpisodeResult> episodes(options.trials);
  {
    Progress bar(options.progress, "random episodes" + tag, options.trials);
    parallel_for(options.trials, options.threads, [&](int i) {
      episodes[i] = run_random_episode(setup, derive_seed("eval-episode", options.seed, i));
      bar.step();
    });
  }
  r.episodes = options.trials;
  for (const auto& e : episodes) {
    r.episode_falls += e.fell;
    r.false_resets += e.false_resets;
  }

  // Pushes at the bar's magnitudes: forward, back, left, right in turn.
  const std::array<std::array<double, 3>, 4> pushes{{{1.0, 0, 0}, {-1.0, 0, 0}, {0, 0.6, 0}, {0, -0.6, 0}}};
  std::vector<PushResult> push_results(options.trials);
  {
    Progress bar(options.progress, "pushes" + tag, options.trials);
    parallel_for(options.trials, options.threads, [&](int i) {
      push_results[i] = run_push_trial(setup, pushes[i % 4], derive_seed("eval-push", options.seed, i));
      bar.step();
    });
  }
  r.push_trials = options.trials;
  for (const auto& p : push_results) r.pushes_survived += p.survived;

  // Falls from strong pushes, caught by the reset policy.
  std::vector<RecoveryResult> falls(options.trials);
  {
    Progress bar(options.progress, "falls and resets" + tag, options.trials);
    parallel_for(options.trials, options.threads, [&](int i) {
      falls[i] = run_fall_recovery_trial(setup, derive_seed("eval-fall", options.seed, i));
      bar.step();
    });
  }
  r.fall_trials = options.trials;
  for (const auto& f : falls) {
    r.falls_induced += f.fell;
    r.resets_triggered += f.fell && f.triggered;
    r.stood_within_8s += f.fell && f.stood;
  }
  return r;
}

std::string format_locomotion_table(const std::vector<LocomotionSuiteResult>& results) {
  std::ostringstream out;
  char line[512];
  out << "| what | bar |";
  for (const auto& r : results) out << " " << r.estimator << " |";
  out << "\n| --- | --- |";
  for (size_t i = 0; i < results.size(); ++i) out << " --- |";
  out << "\n";
  auto row = [&](const char* what, const char* bar, auto cell) {
    out << "| " << what << " | " << bar << " |";
    for (const auto& r : results) out << " " << cell(r) << " |";
    out << "\n";
  };
  row("vx tracking RMSE, |v| ≤ 1.5 (median / worst command)", "≤ 0.10 m/s", [&](const LocomotionSuiteResult& r) {
    std::snprintf(line, sizeof line, "%.3f / %.3f", r.rmse_vx, r.rmse_vx_max);
    return std::string(line);
  });
  row("vy tracking RMSE", "≤ 0.10 m/s", [&](const LocomotionSuiteResult& r) {
    std::snprintf(line, sizeof line, "%.3f", r.rmse_vy);
    return std::string(line);
  });
  row("vx tracking RMSE at vx = 2.0", "report", [&](const LocomotionSuiteResult& r) {
    std::snprintf(line, sizeof line, "%.3f", r.rmse_vx_at_2);
    return std::string(line);
  });
  row("yaw-rate tracking RMSE", "≤ 0.15 rad/s", [&](const LocomotionSuiteResult& r) {
    std::snprintf(line, sizeof line, "%.3f", r.rmse_yaw);
    return std::string(line);
  });
  row("falls in tracking trials", "0", [&](const LocomotionSuiteResult& r) {
    return std::to_string(r.tracking_falls) + " / " + std::to_string(r.tracking_trials);
  });
  row("falls in randomized 20 s episodes", "0", [&](const LocomotionSuiteResult& r) {
    return std::to_string(r.episode_falls) + " / " + std::to_string(r.episodes);
  });
  row("pushes survived (1.0 m/s fwd/back, 0.6 m/s sideways)", "≥ 95 %", [&](const LocomotionSuiteResult& r) {
    std::snprintf(line, sizeof line, "%d / %d", r.pushes_survived, r.push_trials);
    return std::string(line);
  });
  row("strong pushes that made it fall", "—", [&](const LocomotionSuiteResult& r) {
    return std::to_string(r.falls_induced) + " / " + std::to_string(r.fall_trials);
  });
  row("of those: reset triggered / stood within 8 s", "≥ 95 %", [&](const LocomotionSuiteResult& r) {
    return std::to_string(r.resets_triggered) + " / " + std::to_string(r.stood_within_8s);
  });
  row("false reset triggers in the randomized episodes", "0", [&](const LocomotionSuiteResult& r) {
    return std::to_string(r.false_resets);
  });
  return out.str();
}

}  // namespace set
