#pragma once
// The flip trajectory optimizer behind `set-inspector tune --method trajopt`: the cross-entropy
// method (cem_search.h) over a dense flip plan (flip_plan_space.h), each candidate scored on the
// same randomized rollouts from a run (flip_rollout.h) within its iteration, fresh rollouts each
// iteration; checkpointed every iteration and resumable to the same bits.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>

#include "engine/lab/tuning/cem_search.h"
#include "engine/lab/tuning/flip_rollout.h"

namespace set {

struct FlipTrajoptOptions {
  CemOptions cem;
  int rollouts = 6;                 // per candidate and iteration
  int final_rollouts = 40;          // the start plan, the final mean and the best candidate are judged on these
  int knots = 10;                   // of the dense push
  double init_std_fraction = 0.08;  // of each bound's width
  double approach_speed = 1.5;      // m/s: the plan's approach cap (the trot slows to at most this)
  double apex_target = 0.40;        // m: the reward's apex term is full here
  FlipRolloutRange range;
  std::filesystem::path checkpoint;  // written after every iteration
  bool resume = false;               // continue from the checkpoint (its options must match)
};

struct FlipPlanScore {
  double reward = 0;  // mean flip_rollout_reward
  int rollouts = 0, clean = 0, body_contact = 0, trunk_contact = 0, ground_contact = 0;
  double mean_apex = 0, mean_rotation = 0, mean_peak_rotation = 0, mean_takeoff_vz = 0, mean_takeoff_rate = 0,
         mean_flight_time = 0, min_speed = 1e9;
  std::map<std::string, int> verdicts;
  std::map<std::string, int> contacts;  // first body contacts by phase and geom kind ("crouch knee_bump")
  void add(const FlipRollout& r, double apex_target);
};
// "reward 2.1, clean 5/6, body in the air 1, trunk 0, before take-off 2, apex 0.41 m, ...; classes; first contacts".
std::string describe(const FlipPlanScore& s);

// The plan the search starts from: the file's plan with the approach cap, no push_turn, a dense
// push of options.knots knots.
FlipConfig trajopt_start_plan(const FlipConfig& file_plan, const FlipTrajoptOptions& options);

// Rollouts first … first + n − 1 of the plan on `threads` threads, seeds derived from (purpose, seed).
FlipPlanScore score_flip_plan(const TrialSetup& setup, Skill skill, const FlipConfig& plan, const char* purpose,
                              uint64_t seed, int first, int n, int threads, double apex_target,
                              const FlipRolloutRange& range);

struct FlipTrajoptProgress {
  const CemState* state = nullptr;
  const FlipPlanScore* mean = nullptr;  // candidate 0, the mean, on the iteration's rollouts
  const FlipPlanScore* best = nullptr;  // the iteration's best
};

struct FlipTrajoptResult {
  FlipConfig start, mean, best;  // best: of the final mean and the best candidate, judged on the final rollouts
  FlipPlanScore start_score, mean_score, best_candidate_score;
  bool improved = false;  // best beats the start on the final rollouts
};

// Runs (or resumes) options.cem.iterations iterations in all from `start` (a dense plan),
// calling on_iteration after each one's checkpoint is written.
FlipTrajoptResult run_flip_trajopt(const TrialSetup& setup, Skill skill, const FlipConfig& start,
                                   const FlipTrajoptOptions& options,
                                   const std::function<void(const FlipTrajoptProgress&)>& on_iteration = {});

}  // namespace set
