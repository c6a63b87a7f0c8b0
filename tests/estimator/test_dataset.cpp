// Dataset directories: round trip, split by episode, normalization from the training split only.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "estimator/dataset.h"
#include "estimator/io/npy.h"

namespace fs = std::filesystem;
using namespace set;

namespace {

Dataset make_dataset(int episodes, int length) {
  Dataset d;
  for (int e = 0; e < episodes; ++e) {
    d.episode_start.push_back(static_cast<int64_t>(e) * length);
    d.episode_tasks.push_back(e % 2 ? "jump" : "walk");
    for (int t = 0; t < length; ++t) {
      for (int k = 0; k < d.obs_dim; ++k) d.obs.push_back(static_cast<float>(e * 100 + t + k));
      for (int k = 0; k < d.priv_dim; ++k) d.priv.push_back(static_cast<float>(e));
    }
  }
  d.meta["seed"] = 3;
  return d;
}

fs::path temp_dir(const std::string& name) {
  auto dir = fs::temp_directory_path() / ("set_est_ds_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  return dir;
}

}  // namespace

TEST(Dataset, SaveLoadRoundTripKeepsArraysTasksAndMeta) {
  auto dir = temp_dir("rt");
  Dataset d = make_dataset(5, 7);
  save_dataset(dir, d);
  Dataset r = load_dataset(dir);
  EXPECT_EQ(r.obs, d.obs);
  EXPECT_EQ(r.priv, d.priv);
  EXPECT_EQ(r.episode_start, d.episode_start);
  EXPECT_EQ(r.episode_tasks, d.episode_tasks);
  EXPECT_EQ(r.meta.at("seed"), 3);
  EXPECT_EQ(r.rows(), 35);
  EXPECT_EQ(r.episode_length(4), 7);
}

TEST(Dataset, MissingArrayOrInconsistentEpisodesIsAClearError) {
  auto dir = temp_dir("bad");
  save_dataset(dir, make_dataset(3, 4));
  fs::remove(dir / "priv.npy");
  try {
    load_dataset(dir);
    FAIL() << "expected an error";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("priv.npy"), std::string::npos) << e.what();
  }
  save_dataset(dir, make_dataset(3, 4));
  write_npy(dir / "episode_start.npy", std::vector<int64_t>{0, 8, 4});
  EXPECT_THROW(load_dataset(dir), FormatError);
  write_npy(dir / "episode_start.npy", std::vector<int64_t>{0, 4});  // 2 starts, 3 tasks
  EXPECT_THROW(load_dataset(dir), FormatError);
  std::vector<float> wrong(12 * 5, 0.f);
  write_npy(dir / "obs.npy", wrong.data(), 12, 5);
  try {
    load_dataset(dir);
    FAIL() << "expected an error";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("expected 47"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_dataset(temp_dir("nothing")), FormatError);
}

TEST(Dataset, SplitIsByEpisodeDeterministicAndDisjoint) {
  Dataset d = make_dataset(20, 3);
  DatasetSplit a = split_by_episode(d, 0.1, 0.2, 42), b = split_by_episode(d, 0.1, 0.2, 42);
  EXPECT_EQ(a.train, b.train);
  EXPECT_EQ(a.val, b.val);
  EXPECT_EQ(a.test, b.test);
  EXPECT_EQ(a.val.size(), 2u);
  EXPECT_EQ(a.test.size(), 4u);
  EXPECT_EQ(a.train.size(), 14u);
  std::vector<int> all = a.train;
  all.insert(all.end(), a.val.begin(), a.val.end());
  all.insert(all.end(), a.test.begin(), a.test.end());
  std::sort(all.begin(), all.end());
  for (int i = 0; i < 20; ++i) EXPECT_EQ(all[i], i);
  DatasetSplit c = split_by_episode(d, 0.1, 0.2, 43);
  EXPECT_NE(c.test, a.test);
  DatasetSplit tiny = split_by_episode(make_dataset(3, 2), 0.1, 0.1, 1);
  EXPECT_EQ(tiny.train.size(), 1u);
  EXPECT_EQ(tiny.val.size(), 1u);
}

TEST(Dataset, NormalizationUsesOnlyTheGivenEpisodes) {
  Dataset d = make_dataset(4, 10);
  Normalization n = compute_normalization(d, {0, 2});
  // priv is the episode index: mean of {0, 2} is 1, std 1.
  EXPECT_FLOAT_EQ(n.priv_mean[0], 1.f);
  EXPECT_FLOAT_EQ(n.priv_std[0], 1.f);
  // obs[k] = 100 e + t + k over e in {0, 2}, t in 0..9: mean 100 + 4.5 + k.
  EXPECT_NEAR(n.obs_mean[3], 107.5f, 1e-4);
  Normalization one = compute_normalization(d, {1});
  EXPECT_FLOAT_EQ(one.priv_std[2], 1.f);  // constant dimension passes unscaled
  Normalization back = Normalization::from_json(n.to_json(), 47, 4, "x");
  EXPECT_EQ(back.obs_mean, n.obs_mean);
  EXPECT_THROW(Normalization::from_json(n.to_json(), 46, 4, "x"), FormatError);
}

// The leak check's models never see some inputs: 0 for them, the file keeps which, and a bad
// index is a clear error.
TEST(Dataset, IgnoredInputsAreZeroForTheModelAndSurviveTheFile) {
  Dataset d = make_dataset(4, 10);
  Normalization n = compute_normalization(d, {0, 1, 2, 3});
  EXPECT_FALSE(n.to_json().contains("ignored_obs")) << "absent when nothing is ignored";
  n.ignored_obs = {42, 46};
  EXPECT_EQ(n.obs(42, 123.0), 0.f);
  EXPECT_EQ(n.obs(46, -5.0), 0.f);
  EXPECT_FLOAT_EQ(n.obs(3, 200.0), static_cast<float>((200.0 - n.obs_mean[3]) / n.obs_std[3]));
  Normalization back = Normalization::from_json(n.to_json(), 47, 4, "x");
  EXPECT_EQ(back.ignored_obs, (std::vector<int>{42, 46}));
  nlohmann::json bad = n.to_json();
  bad["ignored_obs"] = {47};
  try {
    Normalization::from_json(bad, 47, 4, "weights.safetensors");
    ADD_FAILURE() << "an index past obs_dim loaded";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("ignored_obs"), std::string::npos) << e.what();
  }
}
