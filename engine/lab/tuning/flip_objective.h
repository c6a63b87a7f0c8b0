#pragma once
// How well a flip plan works: the share of Policy II acceptance trials (running at 0.5–1.5 m/s,
// requested at a random time, truth driving with noise and randomization on) that succeed in the
// air — a flip whose trunk touched the floor before the landing (a roll over the ground) counts
// as failed — plus small terms for how close the turn came to a full circle and how upright it
// ended, which shape the search before any trial succeeds.
#include <cstdint>

#include "engine/lab/evaluation/skill_trials.h"

namespace set {

struct FlipScore {
  double score = 0;
  double success_rate = 0;   // succeeded with the trunk off the floor
  double trunk_contact_rate = 0;
  double mean_rotation = 0;  // rad
};

// skill: Backflip or Sideflip; config replaces that skill's plan in setup.policy.
FlipScore score_flip(const TrialSetup& setup, Skill skill, const FlipConfig& config, int trials, uint64_t seed);

}  // namespace set
