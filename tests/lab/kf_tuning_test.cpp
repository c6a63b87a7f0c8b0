// Tuning the KF baseline on validation data (engine/lab/tuning/kf_objective): the cost is the shadow
// RMSE on the validation episodes in units of the bars, it punishes a filter that distrusts its
// legs, the search vector maps back to the config, and the written file reads back.
#include <gtest/gtest.h>

#include <cmath>

#include <unistd.h>

#include "common/paths.h"
#include "engine/lab/collect/collector.h"
#include "engine/lab/tuning/kf_objective.h"
#include "estimator/kf/kalman_filter.h"

namespace set {
namespace {

namespace fs = std::filesystem;

const KfTuningData& walk_data() {
  static const KfTuningData* data = [] {
    const CollectSetup s = load_collect_setup(project_root());
    CollectOptions o = collect_options(s.engine.root);
    o.episodes = 6;
    o.seconds = 3.0;
    o.seed = 11;
    o.progress = false;
    o.design.hold_seconds = {1.0, 1.5};
    o.imu = true;
    const fs::path dir = fs::temp_directory_path() / ("kf_tuning_test_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    DatasetWriter writer(dir, false);
    writer.commit(collect(s, o));
    auto* d = new KfTuningData(load_kf_tuning_data(dir, 0.34, 0.0, 1));
    fs::remove_all(dir);
    return d;
  }();
  return *data;
}

TEST(KfTuning, CostIsTheValidationRmseInBarUnits) {
  const KfTuningData& d = walk_data();
  ASSERT_GE(d.episodes.size(), 1u);
  ASSERT_LT(d.episodes.size(), 6u) << "validation episodes only";
  const KfConfig shipped = KfConfig::read(project_root() / "configs/estimators/kf.json");
  const KfScore s = score_kf(shipped, {d});
  ASSERT_EQ(s.per_dataset.size(), 1u);
  KalmanFilterEstimator kf(shipped);
  const TargetRmse r = offline_rmse(kf, d.dataset, d.episodes, FeedbackMode::Autoregressive, &d.imu);
  EXPECT_EQ(s.per_dataset[0].rows, 150 * static_cast<int64_t>(d.episodes.size()));  // 3 s at 50 Hz each
  EXPECT_DOUBLE_EQ(s.cost, r.rmse[0] / 0.01 + r.rmse[1] / 0.1 + r.rmse[2] / 0.1 + r.rmse[3] / 0.1);

  // Legs trusted as much as a wildly noisy sensor: the velocity follows the accelerometer alone.
  KfConfig deaf = shipped;
  deaf.foot_sensor_noise_velocity = 1e3;
  deaf.foot_sensor_noise_position = 1e3;
  deaf.foot_height_sensor_noise = 1e3;
  EXPECT_GT(score_kf(deaf, {d}).cost, 2 * s.cost);
}

TEST(KfTuning, SearchVectorMapsBackAndTheWrittenFileReadsBack) {
  KfConfig c;
  c.foot_sensor_noise_velocity = 0.07;
  c.trust_window = 0.3;
  c.untrusted_scale = 250;
  const KfConfig back = kf_from_vector(KfConfig{}, kf_vector(c));
  EXPECT_NEAR(back.foot_sensor_noise_velocity, 0.07, 1e-12);
  EXPECT_NEAR(back.untrusted_scale, 250, 1e-9);
  EXPECT_EQ(back.trust_window, 0.3);
  const auto bounds = kf_bounds();
  ASSERT_EQ(bounds.size(), kf_vector(c).size());
  const auto x = kf_vector(KfConfig{});
  for (size_t i = 0; i < x.size(); ++i) {
    EXPECT_GE(x[i], bounds[i][0]) << i;
    EXPECT_LE(x[i], bounds[i][1]) << i;
  }
  const fs::path file = fs::temp_directory_path() / ("kf_tuned_" + std::to_string(::getpid()) + ".json");
  save_kf_config(c, file, "made by a test");
  const KfConfig read = KfConfig::read(file);
  EXPECT_EQ(read.foot_sensor_noise_velocity, 0.07);
  EXPECT_EQ(read.untrusted_scale, 250);
  fs::remove(file);
}

TEST(KfTuning, ADatasetWithoutTheImuExtensionIsAClearError) {
  const fs::path dir = fs::temp_directory_path() / ("kf_no_imu_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  save_dataset(dir, walk_data().dataset);  // obs, priv, episodes only
  try {
    load_kf_tuning_data(dir);
    ADD_FAILURE() << "loaded without imu.npy";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("IMU extension"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(dir.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("collect --imu"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace set
