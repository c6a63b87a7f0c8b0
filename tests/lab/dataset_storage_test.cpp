// How collect stores a dataset: the compact arrays (contacts and state as uint8, no IMU rows unless
// asked for) hold what the collection recorded and load; the IMU extension is there with --imu and
// its absence is a clear error for the Kalman filter's tuning; the parts of a sharded collect merge,
// streamed, into the unsharded dataset byte for byte, and a truncated part is refused by name.
#include <gtest/gtest.h>

#include <filesystem>

#include "common/paths.h"
#include "engine/lab/collect/collect_parts.h"
#include "engine/lab/collect/collector.h"
#include "engine/lab/training/training_data.h"
#include "engine/lab/tuning/kf_objective.h"
#include "estimator/io/npy.h"
#include "tests/common/temp_dir.h"

namespace set {
namespace {

namespace fs = std::filesystem;

using test::read_bytes;

CollectOptions options(bool imu) {
  CollectOptions o = collect_options(project_root());
  o.task = "jump";
  o.episodes = 3;
  o.seconds = 2.0;
  o.seed = 9;
  o.threads = 1;
  o.progress = false;
  o.stand_up = false;
  o.imu = imu;
  return o;
}

TEST(DatasetStorage, CompactArraysHoldTheCollectionAndLoad) {
  const CollectSetup setup = load_collect_setup(project_root());
  const test::TempDir tmp;
  const fs::path dir = tmp.path / "compact";
  const Collection c = collect(setup, options(false));
  {
    DatasetWriter w(dir, false);
    w.commit(c);
  }
  EXPECT_FALSE(fs::exists(dir / "imu.npy"));
  EXPECT_FALSE(fs::exists(dir / "stance_phase.npy"));
  EXPECT_EQ(read_npy_header(dir / "contacts.npy").descr, "|u1");
  EXPECT_EQ(read_npy_header(dir / "state.npy").descr, "|u1");
  EXPECT_EQ(read_npy_header(dir / "obs.npy").descr, "<f4");
  EXPECT_EQ(read_npy_matrix(dir / "contacts.npy", 4).values, c.contacts);
  EXPECT_EQ(read_npy_int64(dir / "state.npy"), c.state);
  const Dataset d = load_dataset(dir);
  EXPECT_EQ(d.obs, c.dataset.obs);
  EXPECT_EQ(d.priv, c.dataset.priv);
  EXPECT_EQ(d.meta.at("imu_recorded"), false);
  EXPECT_FALSE(d.meta.at("arrays").contains("imu"));
  DiskTrainingData disk;
  disk = open_training_data({dir});  // moved in, its files still open
  EXPECT_EQ(disk.dataset.rows(), d.rows());
  EXPECT_EQ(disk.dataset.episodes(), 3);
  EXPECT_EQ(disk.sources.at(0).task, "jump");
  std::vector<float> last(47);
  disk.dataset.read_rows(d.rows() - 1, 1, last.data(), nullptr);
  EXPECT_EQ(last[0], d.obs_row(d.rows() - 1)[0]);
  // The Kalman filter's tuning reads the IMU rows: refused, naming the dataset and the flag.
  try {
    load_kf_tuning_data(dir);
    ADD_FAILURE() << "tuned on a dataset without imu.npy";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find(dir.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("collect --imu"), std::string::npos) << e.what();
  }
}

TEST(DatasetStorage, WithImuTheExtensionIsWrittenAndTheRestIsTheSame) {
  const CollectSetup setup = load_collect_setup(project_root());
  const test::TempDir tmp;
  const fs::path plain = tmp.path / "plain", with = tmp.path / "imu";
  {
    DatasetWriter w(plain, false);
    w.commit(collect(setup, options(false)));
  }
  const Collection c = collect(setup, options(true));
  {
    DatasetWriter w(with, false);
    w.commit(c);
  }
  const ImuRows imu = load_imu_rows(with, c.imu.dt);
  EXPECT_EQ(imu.imu, c.imu.imu);
  EXPECT_EQ(imu.stance_phase, c.imu.stance_phase);
  EXPECT_EQ(imu.rows(), c.dataset.rows());
  for (const char* f :
       {"obs.npy", "priv.npy", "episode_start.npy", "time.npy", "command.npy", "contacts.npy", "state.npy"})
    EXPECT_EQ(read_bytes(plain / f), read_bytes(with / f)) << f;
  EXPECT_NO_THROW(load_kf_tuning_data(with, 0.34, 0.0, 1));
}

TEST(DatasetStorage, PartsMergeStreamedIntoTheUnshardedDatasetAndATruncatedPartIsNamed) {
  const CollectSetup setup = load_collect_setup(project_root());
  for (bool imu : {false, true}) {
    const test::TempDir tmp;
    const fs::path whole = tmp.path / "whole", merged = tmp.path / "merged";
    const CollectOptions o = options(imu);
    {
      DatasetWriter w(whole, false);
      w.commit(collect(setup, o));
    }
    std::vector<fs::path> part_dirs;
    for (int i = 0; i < 2; ++i) {
      CollectOptions s = o;
      s.shard = Shard{i, 2};
      part_dirs.push_back(tmp.path / ("part" + std::to_string(i)));
      write_collect_part(part_dirs.back(), s, record_episodes(setup, s), 1.0, project_root());
    }
    const Parts parts = read_parts(part_dirs);
    const CollectOptions of = collect_options_of(parts, project_root());
    EXPECT_EQ(of.imu, imu);
    {
      DatasetWriter w(merged, false);
      merge_collect_parts(parts, of, setup, w);
    }
    int compared = 0;
    for (const auto& entry : fs::directory_iterator(whole)) {
      const fs::path other = merged / entry.path().filename();
      ASSERT_TRUE(fs::exists(other)) << other;
      EXPECT_EQ(read_bytes(entry.path()), read_bytes(other)) << entry.path().filename();
      ++compared;
    }
    EXPECT_EQ(compared, imu ? 10 : 8);  // the arrays and meta.json
    // A part whose rows are cut short is refused, naming the file; no dataset appears.
    fs::resize_file(part_dirs[1] / "time.npy", fs::file_size(part_dirs[1] / "time.npy") - 8);
    const fs::path refused = tmp.path / "refused";
    try {
      DatasetWriter w(refused, false);
      merge_collect_parts(read_parts(part_dirs), of, setup, w);
      ADD_FAILURE() << "merged a truncated part";
    } catch (const PartError& e) {
      EXPECT_NE(std::string(e.what()).find((part_dirs[1] / "time.npy").string()), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(refused));
  }
}

}  // namespace
}  // namespace set
