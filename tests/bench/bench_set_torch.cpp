// SET against PyTorch on the same weights, same machine, in one run, each side at its best:
//   peak:      one core's fused multiply-add peak (12 independent AVX2 FMA chains), GFLOP/s
//   inference: one tick of a full window (H = 20 steps, 39 tokens), ms, median of repetitions;
//              ours at one thread, PyTorch at 1 and 2 threads; ours as a fraction of the peak
//              measured just before each repetition
//   training:  sequences/s (forward, backward, clipping, AdamW) at batch 64 and 256, 1 and 2
//              threads; PyTorch also with OpenBLAS's own threads at 1 and 2 (OPENBLAS_NUM_THREADS)
// Two rounds, ours and then PyTorch's in each, so that both sample the machine's drift alike.
// Headline: the ratio of each side's best. PyTorch runs tests/estimator/torch_reference.py bench
// with Debian's /usr/bin/python3; the BLAS library it loaded is printed, and with the reference
// BLAS (no libopenblas0-pthread) no ratio is printed at all: that peer would be a crippled one.
// Run: build/bin/bench_set_torch [--weights FILE] [--repetitions R] [--out FILE.md]
#include <immintrin.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "common/paths.h"
#include "common/random.h"
#include "estimator/nn/kernels.h"
#include "estimator/set/set_inference.h"
#include "estimator/train/train_set.h"
#include "tests/estimator/synthetic_data.h"

namespace {

using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string threads_text(int n) { return std::to_string(n) + (n == 1 ? " thread" : " threads"); }

// FLOPs of one token through a block's Linear layers: qkv 3d², proj d², fc 4d², mproj 4d².
double block_row_flops(double d) { return 2 * d * 12 * d; }

// 12 independent chains of 8-wide FMAs (two FMA units of 4-cycle latency need 8 or more): the most
// one core computes. Returns GFLOP/s (2 FLOP per lane per FMA).
__attribute__((target("avx2,fma"))) double fma_peak_gflops() {
  __m256 acc[12];
  for (int i = 0; i < 12; ++i) acc[i] = _mm256_set1_ps(1.f + 1e-3f * i);
  const __m256 a = _mm256_set1_ps(0.999999f), b = _mm256_set1_ps(1e-7f);
  const long iterations = 20'000'000;
  const auto t0 = Clock::now();
  for (long it = 0; it < iterations; ++it)
#pragma GCC unroll 12
    for (int i = 0; i < 12; ++i) acc[i] = _mm256_fmadd_ps(acc[i], a, b);
  const double s = seconds_since(t0);
  __m256 sum = acc[0];
  for (int i = 1; i < 12; ++i) sum = _mm256_add_ps(sum, acc[i]);
  volatile float sink = _mm256_cvtss_f32(sum);  // keeps the chains
  (void)sink;
  return 12.0 * 8 * 2 * iterations / s / 1e9;
}

// FLOPs of one tick: what a plain pass over the whole window computes (every block on every one of
// the 2H - 1 tokens, attention causal), and what ours computes (the last block only the read-out
// row's query, attention output and MLP; its attention scores over the whole row).
struct TickFlops {
  double whole_window = 0, ours = 0;
};

TickFlops tick_flops(const set::SetConfig& c) {
  const double d = c.d_model, od = c.obs_dim, pd = c.priv_dim, n = c.context, T = 2 * n - 1;
  const double embed = 2 * n * od * d + 2 * (n - 1) * pd * d, head = 2 * d * pd;
  const double row = block_row_flops(d);
  const double attention_causal = 2 * 2 * d * T * (T + 1) / 2;  // q k^T and P V, all heads, keys 0..i of row i
  const double attention_full = 2 * 2 * d * T * T;          // ours: whole score rows
  TickFlops f;
  f.whole_window = embed + head + c.blocks * (T * row + attention_causal);
  f.ours = embed + head + (c.blocks - 1) * (T * row + attention_full) + T * 2 * d * 2 * d  // last block: K, V
           + 2 * d * d + 2 * 2 * d * T + 2 * d * (d + 4 * d + 4 * d);                   // one row's Q, attention, rest
  return f;
}

// Forward FLOPs of one training window (H steps, 2H tokens); backward is about twice that.
double train_flops_per_sequence(const set::SetConfig& c) {
  const double d = c.d_model, od = c.obs_dim, pd = c.priv_dim, n = c.context, T = 2 * n;
  const double attention = 2 * 2 * d * T * T;  // full score matrices
  return 3 * (2 * n * (od + pd) * d + c.blocks * (T * block_row_flops(d) + attention) + 2 * n * d * pd);
}

// A tick's ms, one repetition of 500 ticks on an estimator whose window is full.
class TickTimer {
 public:
  explicit TickTimer(const set::SetModelFile& model) : est_(model) {
    set::Rng rng(3);
    for (double& v : o_.values) v = rng.normal();
    for (int t = 0; t < 40; ++t) est_.update(o_, imu_);  // a full window from here on
  }
  double ms() {
    const auto t0 = Clock::now();
    for (int i = 0; i < 500; ++i) {
      o_.values[0] += 1e-3;
      est_.update(o_, imu_);
    }
    return seconds_since(t0) * 1e3 / 500;
  }

 private:
  set::SetEstimator est_;
  set::Observation o_;
  set::ImuExtension imu_;
};

struct TrainPoint {
  int batch, threads;
  std::vector<double> ours;  // sequences/s, every repetition of every round
  double torch[2] = {0, 0};  // OpenBLAS threads 1, 2
};

void time_our_training(const set::Dataset& data, const set::SetConfig& architecture, TrainPoint& p, int repetitions) {
  set::TrainConfig c;
  c.model = "set";
  c.set = architecture;
  c.set.dropout = 0.0;  // the PyTorch model has none
  c.batch_size = p.batch;
  c.chunk_size = 8;
  c.steps = std::max(2, 2560 / p.batch);
  c.threads = p.threads;
  c.warmup_steps = 1;
  c.eval_every = 1000;  // validation only at the end, on few windows
  c.val_windows = 64;
  for (int r = 0; r <= repetitions; ++r) {
    const auto t0 = Clock::now();
    set::train_set(data, c, "", nullptr);
    if (r > 0) p.ours.push_back(c.steps * p.batch / seconds_since(t0));  // the first round warms up
  }
}

nlohmann::json run_torch(const std::string& weights, int repetitions, int blas_threads) {
  const std::string command = "OPENBLAS_NUM_THREADS=" + std::to_string(blas_threads) + " /usr/bin/python3 " +
                              (set::project_root() / "tests/estimator/torch_reference.py").string() + " bench " +
                              weights + " --repetitions " + std::to_string(repetitions);
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  std::string out;
  char buffer[512];
  while (pipe && fgets(buffer, sizeof buffer, pipe.get())) out += buffer;
  try {
    return nlohmann::json::parse(out);
  } catch (const std::exception&) {
    throw std::runtime_error("'" + command + "' printed no result (needs Debian's python3-torch): " + out);
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string weights = (set::project_root() / "assets/weights/set-walk.safetensors").string(), out_path;
  int repetitions = 5;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--weights") && i + 1 < argc) weights = argv[++i];
    else if (!std::strcmp(argv[i], "--repetitions") && i + 1 < argc) repetitions = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--out") && i + 1 < argc) out_path = argv[++i];
    else {
      std::fprintf(stderr, "usage: bench_set_torch [--weights FILE] [--repetitions R] [--out FILE.md]\n");
      return std::strcmp(argv[i], "--help") ? 2 : 0;
    }
  }
  if (!out_path.empty() && !std::ofstream(out_path, std::ios::app)) {
    std::fprintf(stderr, "bench_set_torch: cannot write %s\n", out_path.c_str());
    return 2;
  }
  const set::SetModelFile model = set::load_set_model(weights);
  const set::SetConfig& a = model.config;
  std::fprintf(stderr, "bench_set_torch: peak, tick, our training grid, then PyTorch twice (a few minutes)\n");
  // Two rounds, ours then PyTorch's in each (OpenBLAS at 1 thread, then 2), so that both sides
  // sample the machine's drift alike; in each, the peak and the tick alternate, and each tick's
  // share of the peak is taken against the peak measured just before it.
  std::vector<double> peaks, ticks, shares;
  const TickFlops flops = tick_flops(a);
  TickTimer timer(model);
  const set::Dataset data = set::test::synthetic_dataset(40, 200, 1);
  std::vector<TrainPoint> grid;
  for (int batch : {64, 256})
    for (int threads : {1, 2}) grid.push_back({batch, threads, {}, {0, 0}});
  nlohmann::json torch[2];
  for (int round = 0; round < 2; ++round) {
    for (int r = 0; r < 2 * repetitions; ++r) {
      peaks.push_back(fma_peak_gflops());
      ticks.push_back(timer.ms());
      shares.push_back(flops.ours / (ticks.back() * 1e-3) / 1e9 / peaks.back());
    }
    for (TrainPoint& p : grid) time_our_training(data, a, p, repetitions);
    try {
      torch[round] = run_torch(weights, repetitions, round + 1);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench_set_torch: %s\n", e.what());
      return 1;
    }
  }
  const double peak = median(peaks), tick = median(ticks), share = median(shares);
  for (TrainPoint& p : grid)
    for (int b = 0; b < 2; ++b)
      for (const auto& t : torch[b]["train"])
        if (t["batch"] == p.batch && t["threads"] == p.threads) p.torch[b] = t["sequences_per_s"];

  std::string blas;
  for (const auto& path : torch[0]["blas"]) blas += (blas.empty() ? "" : ", ") + path.get<std::string>();
  const bool openblas = blas.find("openblas") != std::string::npos;
  std::string md;
  auto line = [&](const std::string& s) {
    md += s + "\n";
    std::printf("%s\n", s.c_str());
  };
  char buf[512];
  auto fmt = [&](const char* f, auto... v) {
    std::snprintf(buf, sizeof buf, f, v...);
    return std::string(buf);
  };
  std::string shown = weights;  // inside the source tree: relative to it
  const std::string root = set::project_root().string() + "/";
  if (shown.rfind(root, 0) == 0) shown = shown.substr(root.size());
  md += "# SET against PyTorch, each at its best\n\nWritten by `build/bin/bench_set_torch";
  for (int i = 1; i < argc; ++i) md += std::string(" ") + argv[i];
  md += "` on this machine (" + std::to_string(std::thread::hardware_concurrency()) + " cores).\n\n";
  line(fmt("SET d=%d heads=%d blocks=%d H=%d (%s); 2 rounds of %d repetitions, medians; %s", a.d_model, a.heads,
           a.blocks, a.context, shown.c_str(), repetitions,
           set::kernels::using_avx2() ? "AVX2 + FMA kernels" : "portable kernels"));
  line(fmt("PyTorch %s, BLAS loaded: %s", torch[0]["torch"].get<std::string>().c_str(), blas.empty() ? "none found" : blas.c_str()));
  line("");
  line(fmt("One core's FMA peak: %.1f GFLOP/s (12 AVX2 FMA chains, median of %zu)", peak, peaks.size()));
  line("");
  line("| training (sequences/s) | ours | PyTorch, OpenBLAS 1 thread | PyTorch, OpenBLAS 2 threads |");
  line("| --- | --- | --- | --- |");
  const TrainPoint* ours_best = &grid[0];
  const TrainPoint* torch_best = &grid[0];
  int torch_best_blas = 0;
  for (const TrainPoint& p : grid) {
    line(fmt("| batch %d, %s | %.0f | %.0f | %.0f |", p.batch, threads_text(p.threads).c_str(), median(p.ours),
             p.torch[0], p.torch[1]));
    if (median(p.ours) > median(ours_best->ours)) ours_best = &p;
    for (int b = 0; b < 2; ++b)
      if (p.torch[b] > torch_best->torch[torch_best_blas]) torch_best = &p, torch_best_blas = b;
  }
  const double torch_tick1 = torch[0]["tick_ms"]["1"], torch_tick2 = torch[0]["tick_ms"]["2"];
  double torch_tick = torch_tick1;
  std::string torch_tick_at = threads_text(1) + ", OpenBLAS " + threads_text(1);
  for (int b = 0; b < 2; ++b)
    for (int t : {1, 2})
      if (double v = torch[b]["tick_ms"][std::to_string(t)]; v < torch_tick)
        torch_tick = v, torch_tick_at = threads_text(t) + ", OpenBLAS " + threads_text(b + 1);
  line("");
  line("| inference tick (ms) | ours, 1 thread | PyTorch, 1 thread | PyTorch, 2 threads |");
  line("| --- | --- | --- | --- |");
  line(fmt("| OpenBLAS 1 thread | %.3f | %.3f | %.3f |", tick, torch_tick1, torch_tick2));
  line(fmt("| OpenBLAS 2 threads | | %.3f | %.3f |", torch[1]["tick_ms"]["1"].get<double>(), torch[1]["tick_ms"]["2"].get<double>()));
  line("");
  line(
      fmt("Tick: ours computes %.1f MFLOP (a plain pass over the whole window: %.1f MFLOP), %.1f GFLOP/s; "
          "%.0f %% of one core's FMA peak (median of the %zu pairs of peak and tick)",
          flops.ours / 1e6, flops.whole_window / 1e6, flops.ours / (tick * 1e-3) / 1e9, 100 * share, shares.size()));
  const double train_gflops = median(ours_best->ours) * train_flops_per_sequence(a) / 1e9;
  line(
      fmt("Training: about %.0f MFLOP per sequence (3 x the forward pass); ours at its best %.0f GFLOP/s = %.0f %% of "
          "%d core%s' FMA peak",
          train_flops_per_sequence(a) / 1e6, train_gflops, 100 * train_gflops / (peak * ours_best->threads),
          ours_best->threads, ours_best->threads == 1 ? "" : "s"));
  line("");
  if (!openblas) {
    line("No ratio: PyTorch ran on the reference BLAS, not a fair peer. scripts/setup.sh installs "
         "libopenblas0-pthread; `update-alternatives --display libblas.so.3-x86_64-linux-gnu` shows the one chosen.");
    return 1;
  }
  line(fmt("Best training: ours %.0f sequences/s (batch %d, %s), PyTorch %.0f (batch %d, %s, OpenBLAS %s): %.2fx",
           median(ours_best->ours), ours_best->batch, threads_text(ours_best->threads).c_str(),
           torch_best->torch[torch_best_blas], torch_best->batch, threads_text(torch_best->threads).c_str(),
           threads_text(torch_best_blas + 1).c_str(), median(ours_best->ours) / torch_best->torch[torch_best_blas]));
  line(fmt("Best inference tick: ours %.3f ms (1 thread), PyTorch %.3f ms (%s): %.2fx the speed", tick, torch_tick,
           torch_tick_at.c_str(), torch_tick / tick));
  if (!out_path.empty()) std::ofstream(out_path) << md;
  return 0;
}
