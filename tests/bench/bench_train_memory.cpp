// The trainer's peak memory against the dataset's size (built, never run as a test): writes
// synthetic datasets in collect's file format (obs.npy N x 47 and priv.npy N x 4 float32,
// episode_start.npy, meta.json with one entry per episode in "episodes" as collect writes them),
// --rows rows per episode (collect's episodes have 1000: 20 s at 50 Hz), values drawn at random,
// and trains on each with a fixed small number of steps, each size in a child process of its own:
//   disk    run_training, as `set-inspector train` runs it (the rows read from the files when asked for)
//   memory  the same training on load_training_data's in-memory Dataset (every row held)
// and prints the child's peak resident set (VmHWM of /proc/self/status) when it ends, and its
// resident set before it opened the data. The model is the config's (default
// configs/training/set.json) with --steps steps, 1 thread, a validation every --steps steps over
// at most its val_windows windows, and no test split (test_fraction 0: scoring test episodes is
// inference, not training).
//   build/bin/bench_train_memory [--sizes 1000,10000,100000] [--rows 50] [--steps 20]
//                                [--memory-up-to 100000] [--config FILE] [--dir DIR] [--out FILE]
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/paths.h"
#include "common/random.h"
#include "common/text.h"
#include "engine/lab/training/train_run.h"
#include "engine/lab/training/training_data.h"
#include "estimator/dataset.h"
#include "estimator/io/npy.h"
#include "estimator/io/npy_rows.h"
#include "tests/bench/bench_flags.h"

namespace fs = std::filesystem;

namespace {

// kB of a line of /proc/self/status ("VmHWM:", "VmRSS:").
long status_kb(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key, 0) == 0) return std::stol(line.substr(std::string(key).size()));
  return -1;
}

int64_t bytes_on_disk(const fs::path& dir) {
  int64_t total = 0;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) total += static_cast<int64_t>(e.file_size());
  return total;
}

// The synthetic dataset of `episodes` episodes of `rows` rows in dir (kept when it is there with
// the same shape), written a row block at a time.
void write_dataset(const fs::path& dir, int episodes, int rows) {
  const std::string shape = std::to_string(episodes) + " x " + std::to_string(rows);
  if (fs::exists(dir / "meta.json")) {
    std::ifstream in(dir / "meta.json");
    std::stringstream text;
    text << in.rdbuf();
    if (text.str().find("\"synthetic\": \"" + shape + "\"") != std::string::npos) return;
  }
  fs::remove_all(dir);
  fs::create_directories(dir);
  const int64_t n = static_cast<int64_t>(episodes) * rows;
  set::NpyRowWriter obs(dir / "obs.npy", "<f4", n, set::kObsDim), priv(dir / "priv.npy", "<f4", n, set::kPrivDim);
  std::vector<float> o(static_cast<size_t>(rows) * set::kObsDim), p(static_cast<size_t>(rows) * set::kPrivDim);
  std::vector<int64_t> starts;
  std::vector<std::string> tasks;
  nlohmann::json per_episode = nlohmann::json::array();
  set::Rng rng(7);
  for (int e = 0; e < episodes; ++e) {
    for (float& v : o) v = static_cast<float>(rng.uniform() * 2 - 1);
    for (int r = 0; r < rows; ++r) {
      p[r * 4 + 0] = 0.25f + 0.02f * o[r * set::kObsDim];
      for (int k = 1; k < 4; ++k) p[r * 4 + k] = 0.5f * o[r * set::kObsDim + k];
    }
    obs.append(o.data(), rows);
    priv.append(p.data(), rows);
    starts.push_back(static_cast<int64_t>(e) * rows);
    tasks.push_back("walk");
    per_episode.push_back({{"seed", 1000 + e},
                           {"task", "walk"},
                           {"rows", rows},
                           {"fell", false},
                           {"fell_at", nullptr},
                           {"diverged", false},
                           {"estimator_fault", false},
                           {"rows_cut_after_fall", 0},
                           {"reset_triggers", 0},
                           {"pushes", nlohmann::json::array()},
                           {"skills", nlohmann::json::array()}});
  }
  obs.close();
  priv.close();
  set::write_npy(dir / "episode_start.npy", starts);
  set::write_dataset_meta(dir, {{"task", "walk"}, {"driver", "truth"}, {"synthetic", shape}, {"episodes", per_episode}},
                          set::kObsDim, set::kPrivDim, n, tasks);
}

// write_dataset in a child process, so that what writing it allocated never counts in a
// measured child (each is forked from this process). False when it failed.
bool write_dataset_apart(const fs::path& dir, int episodes, int rows) {
  const pid_t child = fork();
  if (child == 0) {
    try {
      write_dataset(dir, episodes, rows);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench_train_memory: %s\n", e.what());
      _exit(1);
    }
    _exit(0);
  }
  int status = 0;
  waitpid(child, &status, 0);
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

struct Measured {
  long before_kb = -1, peak_kb = -1;
};

// Trains on dir in a child process; the child's resident set before the data and its peak.
Measured measure(const fs::path& dir, const set::TrainConfig& config, bool on_disk, const fs::path& out) {
  int fds[2];
  if (pipe(fds) != 0) return {};
  const pid_t child = fork();
  if (child == 0) {
    close(fds[0]);
    Measured m;
    m.before_kb = status_kb("VmRSS:");
    try {
      if (on_disk) {
        set::TrainRunOptions o;
        o.model = "set";
        o.data = {dir};
        o.out = out;
        o.config = config;
        o.root = set::project_root();
        o.state_every_seconds = 0;
        set::run_training(o);
      } else {
        const set::TrainingData data = set::load_training_data({dir});
        set::trainable_kind("set")->train(data.dataset, config, out.string(), nullptr, {});
      }
      m.peak_kb = status_kb("VmHWM:");
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench_train_memory: %s\n", e.what());
    }
    if (write(fds[1], &m, sizeof m) != sizeof m) _exit(1);
    _exit(0);
  }
  close(fds[1]);
  Measured m;
  if (read(fds[0], &m, sizeof m) != sizeof m) m = {};
  close(fds[0]);
  int status = 0;
  waitpid(child, &status, 0);
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sizes = {1000, 10000, 100000};
  int rows = 50, steps = 20, memory_up_to = 100000;
  fs::path config_file = set::project_root() / "configs/training/set.json", dir = "/tmp/bench_train_memory", out_file;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&] { return set::bench::flag_value(argc, argv, i, "bench_train_memory: "); };
    if (a == "--sizes") {
      sizes.clear();
      for (const auto& s : set::split(value(), ',')) sizes.push_back(std::stoi(s));
    } else if (a == "--rows") {
      rows = std::stoi(value());
    } else if (a == "--steps") {
      steps = std::stoi(value());
    } else if (a == "--memory-up-to") {
      memory_up_to = std::stoi(value());
    } else if (a == "--config") {
      config_file = value();
    } else if (a == "--dir") {
      dir = value();
    } else if (a == "--out") {
      out_file = value();
    } else {
      std::fprintf(stderr, "bench_train_memory: unknown flag %s (see the file's first lines)\n", a.c_str());
      return 2;
    }
  }
  set::TrainConfig config = set::read_train_config(config_file);
  config.steps = steps;
  config.eval_every = steps;
  config.warmup_steps = std::min(config.warmup_steps, steps / 2);
  config.threads = 1;
  config.test_fraction = 0;
  std::ostringstream text;
  text << "$ build/bin/bench_train_memory";
  for (int i = 1; i < argc; ++i) text << ' ' << argv[i];
  text << "\nSynthetic datasets in collect's file format, " << rows
       << " rows per episode (collect's: 1000), values drawn at random; model " << config.model << " ("
       << config_file.filename().string() << ", d_model " << config.set.d_model << ", " << config.set.blocks
       << " blocks, context " << config.set.context << "), " << steps << " steps of " << config.batch_size
       << " windows, 1 thread, validation over at most " << config.val_windows
       << " windows, no test split. Peak resident set (VmHWM) of a child process per size and path;\n"
       << "'before': its resident set before it opened the data. disk: run_training as `train` runs it; memory: "
          "the same training on load_training_data's in-memory Dataset.\n\n";
  char line[256];
  std::snprintf(line, sizeof line, "%10s %12s %12s %10s %14s %16s\n", "episodes", "rows", "data MB", "before MB",
                "disk peak MB", "memory peak MB");
  text << line;
  std::fputs(text.str().c_str(), stdout);
  for (int episodes : sizes) {
    const fs::path data = dir / ("e" + std::to_string(episodes) + "-r" + std::to_string(rows));
    if (!write_dataset_apart(data, episodes, rows)) return 1;
    const fs::path weights = dir / "weights.safetensors";
    const Measured disk = measure(data, config, true, weights);
    Measured memory;
    if (episodes <= memory_up_to) memory = measure(data, config, false, weights);
    char memory_peak[32] = "-";
    if (episodes <= memory_up_to) std::snprintf(memory_peak, sizeof memory_peak, "%.1f", memory.peak_kb / 1024.0);
    std::snprintf(line, sizeof line, "%10d %12lld %12.1f %10.1f %14.1f %16s\n", episodes,
                  static_cast<long long>(episodes) * rows, bytes_on_disk(data) / 1e6, disk.before_kb / 1024.0,
                  disk.peak_kb / 1024.0, memory_peak);
    text << line;
    std::fputs(line, stdout);
    std::fflush(stdout);
  }
  if (!out_file.empty()) std::ofstream(out_file) << text.str();
  return 0;
}
