// run_training stopped midway and resumed: the same weight file as an uninterrupted run, the
// resumable state gone at the end, the validation curve and its figure beside the weights.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/paths.h"
#include "engine/lab/training/train_run.h"
#include "estimator/io/safetensors.h"
#include "estimator/set/set_model.h"
#include "tests/common/csv_file.h"
#include "tests/common/temp_dir.h"
#include "tests/estimator/synthetic_data.h"
#include "tests/lab/train_support.h"

namespace set {
namespace {

namespace fs = std::filesystem;

TrainRunOptions options(const fs::path& data, const fs::path& out) {
  TrainRunOptions o = test::tiny_train_run("set", data, out, 12);
  o.config.eval_every = 3;
  return o;
}

TEST(TrainRun, AStoppedRunResumesToTheSameWeightsAndWritesTheValidationCurve) {
  const test::TempDir dir;
  auto scratch = [&](const std::string& name) { return dir.path / name; };
  const fs::path data = scratch("data");
  save_dataset(data, test::synthetic_dataset(10, 30, 2));
  const fs::path whole = scratch("whole.safetensors"), resumed = scratch("resumed.safetensors");
  const TrainRunResult a = run_training(options(data, whole));
  EXPECT_FALSE(a.stopped);
  EXPECT_FALSE(fs::exists(training_state_path(whole)));

  TrainRunOptions first = options(data, resumed);
  int polls = 0;
  first.stop = [&] { return ++polls == 5; };
  const TrainRunResult stopped = run_training(first);
  EXPECT_TRUE(stopped.stopped);
  EXPECT_FALSE(fs::exists(resumed)) << "no weight file before the run ends";
  EXPECT_TRUE(fs::exists(training_state_path(resumed)));
  TrainRunOptions second = options(data, resumed);
  second.resume = true;
  const TrainRunResult b = run_training(second);
  EXPECT_FALSE(b.stopped);
  EXPECT_FALSE(fs::exists(training_state_path(resumed)));
  EXPECT_EQ(load_set_model(resumed).params, load_set_model(whole).params);
  EXPECT_EQ(b.test_autoregressive.rmse, a.test_autoregressive.rmse);

  const test::CsvFile curve = test::read_csv_file(b.validation_curve);
  EXPECT_EQ(curve.header, "step,val_loss,best_val_loss,train_loss,learning_rate,seconds");
  EXPECT_EQ(curve.rows, 4);
  EXPECT_EQ(b.validation_curve, validation_curve_path(resumed, ".csv"));
  EXPECT_GT(fs::file_size(b.validation_figure), 1000u);

  second.out = scratch("never.safetensors");  // nothing to resume
  EXPECT_THROW(run_training(second), std::invalid_argument);
}

}  // namespace
}  // namespace set
