#pragma once
// The lab's training tests: a run_training of a tiny model (one block) on small batches.
#include <filesystem>
#include <string>

#include "common/paths.h"
#include "engine/lab/training/train_run.h"
#include "tests/estimator/synthetic_data.h"

namespace set::test {

inline TrainRunOptions tiny_train_run(const std::string& model, const std::filesystem::path& data,
                                      const std::filesystem::path& out, int steps) {
  TrainRunOptions o;
  o.model = model;
  o.data = {data};
  o.out = out;
  o.root = project_root();
  o.config = tiny_train_config(model);
  o.config.set.blocks = 1;
  o.config.steps = steps;
  o.config.batch_size = 8;
  o.config.chunk_size = 4;
  o.config.val_windows = 16;
  return o;
}

}  // namespace set::test
