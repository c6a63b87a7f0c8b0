#include "engine/lab/evaluation/locomotion_suite.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "common/random.h"
#include "engine/lab/evaluation/locomotion_suite_config.h"

namespace set {

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

LocomotionSuiteResult run_locomotion_suite(const TrialSetup& setup, const LocomotionSuiteOptions& options) {
  const LocomotionSuiteConfig& config = locomotion_suite_config(setup.engine.root);
  LocomotionSuiteResult r;
  r.estimator = setup.estimator;
  const int per_command = std::max(1, options.trials / config.tracking.trials_per_seed);
  const std::string tag = " (" + setup.estimator + ")";

  // Velocity tracking: each command held, its RMSE after settling (run_tracking_trial).
  enum class Row { Vx, Vy, Fast, YawRate };
  struct Case {
    Command command;
    Row row;
  };
  std::vector<Case> cases;
  for (const Command& c : config.tracking.vx) cases.push_back({c, Row::Vx});
  for (const Command& c : config.tracking.vy) cases.push_back({c, Row::Vy});
  cases.push_back({config.tracking.fast, Row::Fast});
  for (const Command& c : config.tracking.yaw_rate) cases.push_back({c, Row::YawRate});
  const int n_tracking = static_cast<int>(cases.size()) * per_command;
  const auto tracking =
      run_trials<TrackingResult>(n_tracking, options.threads, options.progress, "tracking" + tag, [&](int i) {
        return run_tracking_trial(setup, cases[i / per_command].command, derive_seed("eval-tracking", options.seed, i));
      });
  std::vector<double> vx_rmse, vy_rmse, yaw_rmse, vx2;
  for (int i = 0; i < n_tracking; ++i) {
    const Case& c = cases[i / per_command];
    r.tracking_falls += tracking[i].fell;
    auto& row = c.row == Row::Vx ? vx_rmse : c.row == Row::Vy ? vy_rmse : c.row == Row::Fast ? vx2 : yaw_rmse;
    row.push_back(c.row == Row::Vy        ? tracking[i].rmse_vy
                  : c.row == Row::YawRate ? tracking[i].rmse_yaw
                                          : tracking[i].rmse_vx);
  }
  r.tracking_trials = n_tracking;
  r.rmse_vx = median(vx_rmse);
  r.rmse_vx_max = vx_rmse.empty() ? 0 : *std::max_element(vx_rmse.begin(), vx_rmse.end());
  r.rmse_vy = median(vy_rmse);
  r.rmse_vx_fast = median(vx2);
  r.rmse_yaw = median(yaw_rmse);

  // Randomized episodes.
  const auto episodes = run_trials<EpisodeResult>(
      options.trials, options.threads, options.progress, "random episodes" + tag,
      [&](int i) { return run_random_episode(setup, derive_seed("eval-episode", options.seed, i)); });
  r.episodes = options.trials;
  for (const auto& e : episodes) {
    r.episode_falls += e.fell;
    r.false_resets += e.false_resets;
  }

  // Pushes at the bar's magnitudes (forward, back, left, right), in turn.
  const auto& pushes = config.pushes.dv;
  const auto push_results =
      run_trials<PushResult>(options.trials, options.threads, options.progress, "pushes" + tag, [&](int i) {
        return run_push_trial(setup, pushes[i % pushes.size()], derive_seed("eval-push", options.seed, i));
      });
  r.push_trials = options.trials;
  for (const auto& p : push_results) r.pushes_survived += p.survived;

  // Falls from strong pushes, caught by the reset policy.
  const auto falls = run_trials<RecoveryResult>(
      options.trials, options.threads, options.progress, "falls and resets" + tag,
      [&](int i) { return run_fall_recovery_trial(setup, derive_seed("eval-fall", options.seed, i)); });
  r.fall_trials = options.trials;
  for (const auto& f : falls) {
    r.falls_induced += f.fell;
    r.resets_triggered += f.fell && f.triggered;
    r.stood_up += f.fell && f.stood;
  }
  return r;
}

std::string format_locomotion_table(const LocomotionSuiteConfig& config, const TrialRules& rules,
                                    const std::vector<LocomotionSuiteResult>& results) {
  std::ostringstream out;
  char line[512];
  const auto& bars = config.bars;
  auto text = [&line](const char* format, auto... values) {
    std::snprintf(line, sizeof line, format, values...);
    return std::string(line);
  };
  double vx_max = 0, push_forward = 0, push_sideways = 0;  // m/s, for the rows' names
  for (const Command& c : config.tracking.vx) vx_max = std::max(vx_max, std::abs(c.vx));
  for (const auto& dv : config.pushes.dv) {
    push_forward = std::max(push_forward, std::abs(dv[0]));
    push_sideways = std::max(push_sideways, std::abs(dv[1]));
  }
  const std::string at_most_vx = text("≤ %.2f m/s", bars.vx_rmse), at_most_vy = text("≤ %.2f m/s", bars.vy_rmse),
                    at_most_yaw = text("≤ %.2f rad/s", bars.yaw_rate_rmse),
                    pushes_bar = text("≥ %.0f %%", 100 * bars.pushes_survived),
                    stood_bar = text("≥ %.0f %%", 100 * bars.stood_after_falls);
  const std::string vx_row = text("vx tracking RMSE, |v| ≤ %.1f (median / worst command)", vx_max),
                    fast_row = text("vx tracking RMSE at vx = %.1f", config.tracking.fast.vx),
                    episodes_row = text("falls in randomized %g s episodes", config.episodes.seconds),
                    pushes_row =
                        text("pushes survived (%.1f m/s fwd/back, %.1f m/s sideways)", push_forward, push_sideways),
                    stood_row = text("of those: reset triggered / stood within %g s", rules.fall.stand_within);
  const std::string tracking_falls_bar = std::to_string(bars.tracking_falls),
                    episode_falls_bar = std::to_string(bars.episode_falls),
                    false_resets_bar = std::to_string(bars.false_resets);
  out << "| what | bar |";
  for (const auto& r : results) out << " " << r.estimator << " |";
  out << "\n| --- | --- |";
  for (size_t i = 0; i < results.size(); ++i) out << " --- |";
  out << "\n";
  auto row = [&](const std::string& what, const std::string& bar, auto cell) {
    out << "| " << what << " | " << bar << " |";
    for (const auto& r : results) out << " " << cell(r) << " |";
    out << "\n";
  };
  row(vx_row, at_most_vx, [&](const LocomotionSuiteResult& r) {
    std::snprintf(line, sizeof line, "%.3f / %.3f", r.rmse_vx, r.rmse_vx_max);
    return std::string(line);
  });
  row("vy tracking RMSE", at_most_vy, [&](const LocomotionSuiteResult& r) {
    std::snprintf(line, sizeof line, "%.3f", r.rmse_vy);
    return std::string(line);
  });
  row(fast_row, "report", [&](const LocomotionSuiteResult& r) {
    std::snprintf(line, sizeof line, "%.3f", r.rmse_vx_fast);
    return std::string(line);
  });
  row("yaw-rate tracking RMSE", at_most_yaw, [&](const LocomotionSuiteResult& r) {
    std::snprintf(line, sizeof line, "%.3f", r.rmse_yaw);
    return std::string(line);
  });
  row("falls in tracking trials", tracking_falls_bar, [&](const LocomotionSuiteResult& r) {
    return std::to_string(r.tracking_falls) + " / " + std::to_string(r.tracking_trials);
  });
  row(episodes_row, episode_falls_bar, [&](const LocomotionSuiteResult& r) {
    return std::to_string(r.episode_falls) + " / " + std::to_string(r.episodes);
  });
  row(pushes_row, pushes_bar, [&](const LocomotionSuiteResult& r) {
    std::snprintf(line, sizeof line, "%d / %d", r.pushes_survived, r.push_trials);
    return std::string(line);
  });
  row("strong pushes that made it fall", "—", [&](const LocomotionSuiteResult& r) {
    return std::to_string(r.falls_induced) + " / " + std::to_string(r.fall_trials);
  });
  row(stood_row, stood_bar, [&](const LocomotionSuiteResult& r) {
    return std::to_string(r.resets_triggered) + " / " + std::to_string(r.stood_up);
  });
  row("false reset triggers in the randomized episodes", false_resets_bar,
      [&](const LocomotionSuiteResult& r) { return std::to_string(r.false_resets); });
  return out.str();
}

}  // namespace set
