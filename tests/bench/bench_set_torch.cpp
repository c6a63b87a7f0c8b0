// SET against PyTorch on the same weights, same machine, in one run (issue 5):
//   inference: one tick of a full window (H = 20, 40 tokens), one thread, median of repetitions;
//   training: sequences/s at batch 64 (forward, backward, clipping, AdamW), two threads.
// PyTorch runs tests/estimator/torch_reference.py bench with Debian's /usr/bin/python3.
// Run: build/bin/bench_set_torch [--weights FILE] [--repetitions R]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/paths.h"
#include "common/random.h"
#include "estimator/set/set_inference.h"
#include "estimator/train/train_set.h"
#include "tests/estimator/synthetic_data.h"

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double our_tick_ms(const set::SetModelFile& model, int repetitions) {
  set::SetEstimator est(model);
  set::Observation o;
  set::ImuExtension imu;
  set::Rng rng(3);
  for (double& v : o.values) v = rng.normal();
  for (int t = 0; t < 40; ++t) est.update(o, imu);  // a full window from here on
  std::vector<double> ms;
  for (int r = 0; r < repetitions; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < 200; ++i) {
      o.values[0] += 1e-3;
      est.update(o, imu);
    }
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / 200);
  }
  return median(ms);
}

double our_train_sequences_per_s(const set::SetConfig& architecture, int repetitions) {
  const set::Dataset data = set::test::synthetic_dataset(40, 200, 1);
  set::TrainConfig c;
  c.model = "set";
  c.set = architecture;
  c.set.dropout = 0.0;  // the PyTorch model has none
  c.steps = 10;
  c.batch_size = 64;
  c.chunk_size = 8;
  c.threads = 2;
  c.warmup_steps = 1;
  c.eval_every = 1000;  // validation only at the end, on few windows
  c.val_windows = 64;
  std::vector<double> rates;
  for (int r = 0; r <= repetitions; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    set::train_set(data, c, "", nullptr);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (r > 0) rates.push_back(c.steps * c.batch_size / s);  // the first round warms up
  }
  return median(rates);
}

}  // namespace

int main(int argc, char** argv) {
  std::string weights = (set::project_root() / "assets/weights/set-walk.safetensors").string();
  int repetitions = 5;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--weights") && i + 1 < argc) weights = argv[++i];
    else if (!std::strcmp(argv[i], "--repetitions") && i + 1 < argc) repetitions = std::max(1, std::atoi(argv[++i]));
    else {
      std::fprintf(stderr, "usage: bench_set_torch [--weights FILE] [--repetitions R]\n");
      return 2;
    }
  }
  const set::SetModelFile model = set::load_set_model(weights);
  const set::SetConfig& a = model.config;
  std::printf("SET d=%d heads=%d blocks=%d H=%d (%s), %d repetitions\n", a.d_model, a.heads, a.blocks, a.context,
              weights.c_str(), repetitions);
  const double tick = our_tick_ms(model, repetitions);
  const double train = our_train_sequences_per_s(a, repetitions);
  const std::string command = "/usr/bin/python3 " + (set::project_root() / "tests/estimator/torch_reference.py").string() +
                              " bench " + weights + " --repetitions " + std::to_string(repetitions);
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  std::string out;
  char buffer[512];
  while (pipe && fgets(buffer, sizeof buffer, pipe.get())) out += buffer;
  nlohmann::json torch;
  try {
    torch = nlohmann::json::parse(out);
  } catch (const std::exception&) {
    std::fprintf(stderr, "bench_set_torch: '%s' printed no result (needs Debian's python3-torch): %s\n", command.c_str(),
                 out.c_str());
    return 1;
  }
  const double torch_tick = torch["tick_ms_median"], torch_train = torch["train_sequences_per_s_median"];
  std::printf("| what | ours | PyTorch %s | ours / PyTorch |\n| --- | --- | --- | --- |\n",
              torch["torch"].get<std::string>().c_str());
  std::printf("| inference tick, 1 thread (ms, median) | %.3f | %.3f | %.2f× the speed |\n", tick, torch_tick, torch_tick / tick);
  std::printf("| training, batch 64, 2 threads (sequences/s, median) | %.0f | %.0f | %.2f× |\n", train, torch_train,
              train / torch_train);
  return 0;
}
