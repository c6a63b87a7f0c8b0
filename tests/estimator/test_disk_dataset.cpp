// Datasets read from disk (estimator/disk_dataset.h) and a row at a time (estimator/io/npy_rows.h):
// the same rows, normalization and training as the in-memory Dataset, datasets with wider dtypes and
// the IMU arrays load, and a truncated, corrupt or mismatched file is a FormatError naming it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "estimator/dataset.h"
#include "estimator/disk_dataset.h"
#include "estimator/io/npy.h"
#include "estimator/io/npy_rows.h"
#include "estimator/train/train_mlp.h"
#include "estimator/train/train_set.h"
#include "synthetic_data.h"
#include "tests/common/fuzz.h"
#include "tests/common/temp_dir.h"

namespace fs = std::filesystem;
using namespace set;

namespace {

fs::path temp_dir(const std::string& name) {
  auto dir = fs::temp_directory_path() / ("set_disk_ds_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  return dir;
}

// The FormatError's text, or "" when f throws none.
template <typename F>
std::string format_error(F&& f) {
  try {
    f();
  } catch (const FormatError& e) {
    return e.what();
  }
  return "";
}

void truncate_file(const fs::path& file, int64_t bytes_off) {
  fs::resize_file(file, fs::file_size(file) - static_cast<uintmax_t>(bytes_off));
}

}  // namespace

TEST(DiskDataset, ReadsTheRowsTheInMemoryDatasetHoldsAcrossConcatenatedDirectories) {
  const fs::path a = temp_dir("a"), b = temp_dir("b");
  const Dataset da = test::synthetic_dataset(3, 11, 1), db = test::synthetic_dataset(2, 9, 2);
  save_dataset(a, da);
  save_dataset(b, db);
  DiskDataset disk;
  disk.append(a);
  disk.append(b);
  ASSERT_EQ(disk.rows(), 33 + 18);
  EXPECT_EQ(disk.episode_start, (std::vector<int64_t>{0, 11, 22, 33, 42}));
  EXPECT_EQ(disk.episode_tasks.size(), 5u);
  Dataset all = da;
  for (int64_t s : db.episode_start) all.episode_start.push_back(s + da.rows());
  all.episode_tasks.insert(all.episode_tasks.end(), db.episode_tasks.begin(), db.episode_tasks.end());
  all.obs.insert(all.obs.end(), db.obs.begin(), db.obs.end());
  all.priv.insert(all.priv.end(), db.priv.begin(), db.priv.end());
  for (int64_t first : {0, 5, 30, 33, 50})  // 30: a read across the two directories
    for (int64_t count : {1, 3}) {
      if (first + count > all.rows()) continue;
      std::vector<float> o1(count * 47), p1(count * 4), o2(count * 47), p2(count * 4);
      all.read_rows(first, count, o1.data(), p1.data());
      disk.read_rows(first, count, o2.data(), p2.data());
      EXPECT_EQ(o1, o2) << "rows from " << first;
      EXPECT_EQ(p1, p2) << "rows from " << first;
    }
  std::vector<float> only_priv(4);
  disk.read_rows(40, 1, nullptr, only_priv.data());
  EXPECT_EQ(only_priv[0], all.priv_row(40)[0]);
  const std::vector<int> episodes = {0, 3, 4};
  const Normalization n1 = compute_normalization(all, episodes), n2 = compute_normalization(disk, episodes);
  EXPECT_EQ(n1.obs_mean, n2.obs_mean);
  EXPECT_EQ(n1.obs_std, n2.obs_std);
  EXPECT_EQ(n1.priv_mean, n2.priv_mean);
  EXPECT_EQ(n1.priv_std, n2.priv_std);
  EXPECT_NE(format_error([&] { disk.read_rows(50, 2, nullptr, only_priv.data()); }), "");
  fs::remove_all(a.parent_path());
}

// The trainer reads its windows through DatasetRows: from disk it makes the same weights, bit for bit.
TEST(DiskDataset, TrainingOnItGivesTheInMemoryWeightsBitForBit) {
  const fs::path dir = temp_dir("train");
  const Dataset data = test::synthetic_dataset(8, 25, 3);
  save_dataset(dir, data);
  DiskDataset disk;
  disk.append(dir);
  for (const std::string model : {"set", "mlp"}) {
    TrainConfig c = test::tiny_train_config(model);
    c.steps = 6;
    c.eval_every = 3;
    c.feedback_noise_std = model == "set" ? 0.1 : 0.0;
    c.val_windows = 7;  // a spread subset of the validation windows
    const auto train = model == "set" ? train_set : train_mlp;
    const TrainResult memory = train(data, c, "", nullptr, {}), on_disk = train(disk, c, "", nullptr, {});
    EXPECT_EQ(memory.best_params, on_disk.best_params) << model;
    ASSERT_EQ(memory.curve.size(), on_disk.curve.size());
    for (size_t i = 0; i < memory.curve.size(); ++i) EXPECT_EQ(memory.curve[i].train_loss, on_disk.curve[i].train_loss);
    EXPECT_EQ(memory.initial_val_loss, on_disk.initial_val_loss) << model;
  }
  fs::remove_all(dir.parent_path());
}

// A dataset with int64 state, float32 contacts, the IMU arrays and a float64 array as numpy saves
// one: both readers take it.
TEST(DiskDataset, ADatasetWithImuInt64StateAndFloatContactsLoads) {
  const fs::path dir = temp_dir("old");
  Dataset d = test::synthetic_dataset(2, 6, 4);
  save_dataset(dir, d);
  std::vector<double> priv64(d.priv.begin(), d.priv.end());
  write_npy(dir / "state.npy", std::vector<int64_t>(12, 2));
  const std::vector<float> contacts(12 * 4, 1.f), imu(12 * 121, 0.f), stance(12 * 4, 0.5f);
  write_npy(dir / "contacts.npy", contacts.data(), 12, 4);
  write_npy(dir / "imu.npy", imu.data(), 12, 121);
  write_npy(dir / "stance_phase.npy", stance.data(), 12, 4);
  {  // priv.npy as float64, as numpy.save writes a float64 array
    const std::string header = npy_header_bytes("<f8", {12, 4});
    std::ofstream out(dir / "priv.npy", std::ios::binary | std::ios::trunc);
    out.write(header.data(), static_cast<std::streamsize>(header.size()));
    out.write(reinterpret_cast<const char*>(priv64.data()), static_cast<std::streamsize>(priv64.size() * 8));
  }
  const Dataset memory = load_dataset(dir);
  DiskDataset disk;
  disk.append(dir);
  std::vector<float> priv(12 * 4);
  disk.read_rows(0, 12, nullptr, priv.data());
  EXPECT_EQ(priv, memory.priv);
  EXPECT_EQ(priv, d.priv);
  EXPECT_EQ(read_npy_int64(dir / "state.npy"), std::vector<int64_t>(12, 2));
  EXPECT_EQ(read_npy_matrix(dir / "contacts.npy", 4).values, contacts);
  fs::remove_all(dir.parent_path());
}

TEST(DiskDataset, ATruncatedOrCorruptFileIsAFormatErrorNamingIt) {
  const Dataset d = test::synthetic_dataset(3, 10, 5);
  {  // obs.npy cut short: refused when opened
    const fs::path dir = temp_dir("short");
    save_dataset(dir, d);
    truncate_file(dir / "obs.npy", 10);
    DiskDataset disk;
    const std::string e = format_error([&] { disk.append(dir); });
    EXPECT_NE(e.find((dir / "obs.npy").string()), std::string::npos) << e;
    EXPECT_NE(e.find("truncated"), std::string::npos) << e;
    EXPECT_NE(format_error([&] { load_dataset(dir); }).find("obs.npy"), std::string::npos);
  }
  {  // a header cut inside: refused when opened
    const fs::path dir = temp_dir("header");
    save_dataset(dir, d);
    fs::resize_file(dir / "priv.npy", 30);
    DiskDataset disk;
    EXPECT_NE(format_error([&] { disk.append(dir); }).find((dir / "priv.npy").string()), std::string::npos);
  }
  {  // a value that is not finite: refused when its row is read, naming the file, row and column
    const fs::path dir = temp_dir("nan");
    Dataset bad = d;
    bad.obs[17 * 47 + 3] = std::numeric_limits<float>::quiet_NaN();
    save_dataset(dir, bad);
    DiskDataset disk;
    disk.append(dir);
    std::vector<float> obs(47 * 4);
    EXPECT_EQ(format_error([&] { disk.read_rows(10, 4, obs.data(), nullptr); }), "");
    const std::string e = format_error([&] { disk.read_rows(16, 4, obs.data(), nullptr); });
    EXPECT_NE(e.find((dir / "obs.npy").string()), std::string::npos) << e;
    EXPECT_NE(e.find("row 17, column 3"), std::string::npos) << e;
  }
  {  // rows that disagree with meta.json, a wrong width, episode starts out of order
    const fs::path dir = temp_dir("mismatch");
    save_dataset(dir, d);
    const std::vector<float> narrow(30 * 3, 0.f);
    write_npy(dir / "priv.npy", narrow.data(), 30, 3);
    DiskDataset disk;
    EXPECT_NE(format_error([&] { disk.append(dir); }).find("priv.npy: has 3 columns, expected 4"), std::string::npos);
    save_dataset(dir, d);
    write_npy(dir / "episode_start.npy", std::vector<int64_t>{0, 20, 10});
    EXPECT_NE(format_error([&] { disk.append(dir); }).find("episode_start"), std::string::npos);
    fs::remove(dir / "meta.json");
    EXPECT_NE(format_error([&] { disk.append(dir); }).find("meta.json"), std::string::npos);
    EXPECT_EQ(disk.rows(), 0);  // nothing appended by a refused directory
  }
  {  // dimensions that differ from the directory before
    const fs::path a = temp_dir("dims-a"), b = temp_dir("dims-b");
    save_dataset(a, d);
    Dataset wide;
    wide.obs_dim = 5;
    wide.obs.assign(5 * 4, 0.f);
    wide.priv.assign(4 * 4, 0.f);
    wide.episode_start = {0};
    wide.episode_tasks = {"walk"};
    save_dataset(b, wide);
    DiskDataset disk;
    disk.append(a);
    EXPECT_NE(format_error([&] { disk.append(b); }).find("differ"), std::string::npos);
  }
  fs::remove_all(temp_dir("x").parent_path());
}

TEST(DiskDataset, MetaIsReadWithItsListsSkippedButTheTasks) {
  const fs::path dir = temp_dir("meta");
  Dataset d = test::synthetic_dataset(2, 5, 6);
  d.meta = {{"task", "walk"}, {"episodes", {{{"seed", 1}}, {{"seed", 2}}}}, {"counts", {{"rows", 10}}}, {"seed", 4}};
  save_dataset(dir, d);
  const nlohmann::json meta = read_dataset_meta_scalars(dir, {"episode_tasks"});
  EXPECT_EQ(meta.at("task"), "walk");
  EXPECT_EQ(meta.at("seed"), 4);
  EXPECT_EQ(meta.at("episode_tasks").size(), 2u);
  EXPECT_FALSE(meta.contains("episodes"));
  EXPECT_FALSE(meta.contains("counts"));
  DiskDataset disk;
  const nlohmann::json appended = disk.append(dir);
  EXPECT_EQ(appended.at("task"), "walk");
  EXPECT_FALSE(appended.contains("episode_tasks"));
  fs::remove_all(dir.parent_path());
}

TEST(NpyRows, WritesAndReadsRowsInRunsAsNumpyLaysThemOut) {
  const fs::path dir = temp_dir("rows");
  fs::create_directories(dir);
  {
    NpyRowWriter w(dir / "u8.npy", "|u1", 5, 2);
    const uint8_t first[6] = {0, 1, 1, 0, 1, 1};
    const uint8_t last[4] = {0, 0, 1, 0};
    w.append(first, 3);
    w.append(last, 2);
    w.close();
  }
  std::vector<uint8_t> bytes = {0, 1, 1, 0, 1, 1, 0, 0, 1, 0};
  write_npy(dir / "same.npy", bytes.data(), 5, 2);
  std::ifstream x(dir / "u8.npy", std::ios::binary), y(dir / "same.npy", std::ios::binary);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(x), {}), std::string(std::istreambuf_iterator<char>(y), {}));
  const NpyRowReader r(dir / "u8.npy", 2);
  EXPECT_EQ(r.descr(), "|u1");
  std::vector<float> values(4);
  r.read_floats(3, 2, values.data());
  EXPECT_EQ(values, (std::vector<float>{0, 0, 1, 0}));
  EXPECT_EQ(read_npy_matrix(dir / "u8.npy", 2).values[1], 1.f);
  {
    NpyRowWriter w(dir / "short.npy", "<f4", 3, 1);
    const float one = 1.f;
    w.append(&one, 1);
    EXPECT_NE(format_error([&] { w.close(); }).find("1 rows written, 3 declared"), std::string::npos);
  }
  write_npy(dir / "state.npy", std::vector<uint8_t>{3, 4, 5});
  EXPECT_EQ(read_npy_int64(dir / "state.npy"), (std::vector<int64_t>{3, 4, 5}));
  EXPECT_NE(format_error([&] { NpyRowReader(dir / "state.npy", 2); }).find("expected 2"), std::string::npos);
  fs::remove_all(dir.parent_path());
}

// Seeded mutations of each file of a dataset never crash or hang the on-disk reader: it refuses
// them with an error naming a file of the dataset (a width in meta.json that obs.npy does not have
// names obs.npy), or reads every row.
TEST(FuzzDiskDataset, MutatedFilesAreRefusedCleanlyOrRead) {
  const fs::path dir = temp_dir("fuzz");
  save_dataset(dir, test::synthetic_dataset(3, 10, 7));
  const auto read_all = [&] {
    DiskDataset disk;
    disk.append(dir);
    std::vector<float> obs(static_cast<size_t>(disk.rows()) * 47), priv(static_cast<size_t>(disk.rows()) * 4);
    disk.read_rows(0, disk.rows(), obs.data(), priv.data());
  };
  uint64_t seed = 31;
  for (const char* name : {"obs.npy", "priv.npy", "episode_start.npy", "meta.json"}) {
    const std::string original = test::read_bytes(dir / name);
    test::Mutator mutate(seed++);
    for (int i = 0; i < test::fuzz_cases(100); ++i) {
      test::write_bytes(dir / name, mutate.bytes(original, 256));
      EXPECT_EQ(test::run_case(read_all, test::names(dir.string())), "") << name << " case " << i;
    }
    test::write_bytes(dir / name, original);
  }
  fs::remove_all(dir.parent_path());
}
