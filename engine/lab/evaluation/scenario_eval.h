#pragma once
// eval --scenario's runs: each listed estimator drives a run of the same trials (the spec's
// shard of them), every listed estimator scored in shadow on each.
#include <vector>

#include "engine/lab/evaluation/scenario_run.h"
#include "engine/lab/evaluation/trial_log.h"

namespace set {

// One run per estimator in spec.estimators, in that order, each driven by it; the logs of all
// runs one after another. progress: a bar on stderr over every trial of every run.
std::vector<TrialLog> run_each_driver(ScenarioRunSpec spec, int threads, bool progress);

// Seconds one trial takes here on one thread: trial 0 with the first estimator driving, run once
// untimed (it loads the weights), then once timed. Every driver scores the same estimators, so
// a trial costs about the same whichever drives.
double time_one_trial(ScenarioRunSpec spec);

}  // namespace set
