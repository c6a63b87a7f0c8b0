#include "engine/lab/tuning/flip_trajopt.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "common/parallel_for.h"
#include "common/random.h"
#include "engine/lab/tuning/flip_plan_space.h"
#include "engine/policy/skill_table.h"

namespace set {

void FlipPlanScore::add(const FlipRollout& r, double apex_target) {
  const double n = ++rollouts;
  reward += (flip_rollout_reward(r, apex_target) - reward) / n;
  clean += r.success && !r.body_contact && !r.trunk_contact;
  body_contact += r.body_contact;
  trunk_contact += r.trunk_contact;
  ground_contact += r.ground_contact;
  mean_apex += (r.apex - mean_apex) / n;
  mean_rotation += (r.rotation - mean_rotation) / n;
  mean_peak_rotation += (r.peak_rotation - mean_peak_rotation) / n;
  mean_takeoff_vz += (r.takeoff_vz - mean_takeoff_vz) / n;
  mean_takeoff_rate += (r.takeoff_rate - mean_takeoff_rate) / n;
  mean_flight_time += (r.flight_time - mean_flight_time) / n;
  if (r.accepted) min_speed = std::min(min_speed, r.min_speed_before_push);
  ++verdicts[r.verdict];
  if (r.body_contact || r.ground_contact) {
    const size_t leg = r.contact_geom.find('_');
    ++contacts[r.contact_phase + " " + (leg == 2 ? r.contact_geom.substr(3) : r.contact_geom)];
  }
}

std::string describe(const FlipPlanScore& s) {
  std::string classes;
  for (const std::string& v : flip_failure_classes()) {
    auto it = s.verdicts.find(v);
    if (it == s.verdicts.end() || v == "success") continue;
    classes += (classes.empty() ? "" : ", ") + v + " " + std::to_string(it->second);
  }
  std::string where;
  for (const auto& [what, n] : s.contacts) where += (where.empty() ? "" : ", ") + what + " " + std::to_string(n);
  if (!where.empty()) classes += (classes.empty() ? "" : "; ") + std::string("first contacts: ") + where;
  char line[700];
  std::snprintf(line, sizeof line,
                "reward %.3f, clean %d/%d, body in the air %d, trunk %d, before take-off %d, apex %.3f m, turn %.0f "
                "deg (peak %.0f), "
                "take-off vz %.2f m/s, rate %.1f rad/s, flight %.3f s, slowest %.2f m/s%s%s",
                s.reward, s.clean, s.rollouts, s.body_contact, s.trunk_contact, s.ground_contact, s.mean_apex,
                s.mean_rotation * 180 / M_PI, s.mean_peak_rotation * 180 / M_PI, s.mean_takeoff_vz, s.mean_takeoff_rate,
                s.mean_flight_time, s.min_speed > 1e8 ? 0.0 : s.min_speed, classes.empty() ? "" : "; ",
                classes.c_str());
  return line;
}

FlipConfig trajopt_start_plan(const FlipConfig& file_plan, const FlipTrajoptOptions& options) {
  FlipConfig c = file_plan;
  c.approach_speed = options.approach_speed;
  c.push_turn = 0;
  c = dense_flip_plan(c, options.knots);
  const auto bounds = dense_plan_bounds(c, 1e9);
  std::vector<double> x = dense_plan_vector(c);
  for (size_t i = 0; i < x.size(); ++i) x[i] = std::clamp(x[i], bounds[i][0], bounds[i][1]);
  set_dense_plan_vector(c, x);
  return c;
}

FlipPlanScore score_flip_plan(const TrialSetup& setup, Skill skill, const FlipConfig& plan, const char* purpose,
                              uint64_t seed, int first, int n, int threads, double apex_target,
                              const FlipRolloutRange& range) {
  TrialSetup with_plan = setup;
  with_plan.policy.*skill_entry(skill).flip = plan;
  std::vector<FlipRollout> rollouts(n);
  parallel_for(n, threads, [&](int i) {
    rollouts[i] =
        run_flip_rollout(with_plan, skill, range, derive_seed(purpose, seed, static_cast<uint64_t>(first + i)));
  });
  FlipPlanScore s;
  for (const FlipRollout& r : rollouts) s.add(r, apex_target);
  return s;
}

namespace {

nlohmann::json run_meta(Skill skill, const FlipConfig& start, const FlipTrajoptOptions& o) {
  const std::vector<double> start_vector = dense_plan_vector(start);
  return {{"skill", skill_name(skill)},
          {"seed", o.cem.seed},
          {"population", o.cem.population},
          {"elites", o.cem.elites},
          {"rollouts", o.rollouts},
          {"knots", o.knots},
          {"dimension", start_vector.size()},
          {"start", start_vector},
          {"min_std_fraction", o.cem.min_std_fraction},
          {"apex_target", o.apex_target},
          {"speed", {o.range.speed[0], o.range.speed[1]}},
          {"yaw_rate", o.range.yaw_rate},
          {"request_at", {o.range.request_at[0], o.range.request_at[1]}}};
}

}  // namespace

FlipTrajoptResult run_flip_trajopt(const TrialSetup& setup, Skill skill, const FlipConfig& start,
                                   const FlipTrajoptOptions& options,
                                   const std::function<void(const FlipTrajoptProgress&)>& on_iteration) {
  if (!is_flip(skill)) throw std::invalid_argument(std::string("trajopt needs a flip, not ") + skill_name(skill));
  const double limit = setup.engine.robot.torque_limit;
  const auto bounds = dense_plan_bounds(start, limit);
  const nlohmann::json meta = run_meta(skill, start, options);
  CemState state;
  if (options.resume) {
    nlohmann::json saved;
    state = load_cem_state(options.checkpoint, &saved);
    if (saved != meta)
      throw std::runtime_error(options.checkpoint.string() +
                               ": the checkpoint is of another run (skill, seed, population, elites, rollouts, knots, "
                               "start plan or rollout range differ)");
  } else {
    state.mean = dense_plan_vector(start);
    for (size_t i = 0; i < bounds.size(); ++i) {
      state.mean[i] = std::clamp(state.mean[i], bounds[i][0], bounds[i][1]);
      state.stddev.push_back(options.init_std_fraction * (bounds[i][1] - bounds[i][0]));
    }
  }
  auto plan_of = [&](const std::vector<double>& x) {
    FlipConfig c = start;
    set_dense_plan_vector(c, x);
    return c;
  };
  std::vector<FlipPlanScore> scores(options.cem.population);
  auto objective = [&](const std::vector<double>& x, int iteration, int candidate) {
    scores[candidate] =
        score_flip_plan(setup, skill, plan_of(x), "trajopt-rollout", options.cem.seed, iteration * options.rollouts,
                        options.rollouts, 1, options.apex_target, options.range);
    return scores[candidate].reward;
  };
  while (state.iteration < options.cem.iterations) {
    state = cem_search_step(std::move(state), bounds, objective, options.cem);
    if (!options.checkpoint.empty()) save_cem_state(state, meta, options.checkpoint);
    if (on_iteration) {
      const auto best =
          std::max_element(scores.begin(), scores.end(),
                           [](const FlipPlanScore& a, const FlipPlanScore& b) { return a.reward < b.reward; });
      on_iteration({&state, &scores[0], &*best});
    }
  }
  FlipTrajoptResult r;
  r.start = start;
  r.mean = plan_of(state.mean);
  const FlipConfig best_candidate = state.best.empty() ? r.mean : plan_of(state.best);
  auto judge = [&](const FlipConfig& plan) {
    return score_flip_plan(setup, skill, plan, "trajopt-final", options.cem.seed, 0, options.final_rollouts,
                           options.cem.threads, options.apex_target, options.range);
  };
  r.start_score = judge(start);
  r.mean_score = judge(r.mean);
  r.best_candidate_score = judge(best_candidate);
  const bool mean_wins = r.mean_score.reward >= r.best_candidate_score.reward;
  r.best = mean_wins ? r.mean : best_candidate;
  const FlipPlanScore& chosen = mean_wins ? r.mean_score : r.best_candidate_score;
  r.improved = chosen.reward > r.start_score.reward;
  check_flip_torques(r.best, limit, "the optimized plan");
  return r;
}

}  // namespace set
