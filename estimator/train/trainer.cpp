#include "estimator/train/trainer.h"

#include <algorithm>
#include <chrono>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <thread>

#include "common/random.h"
#include "estimator/io/safetensors.h"
#include "estimator/nn/adamw.h"
#include "estimator/types.h"

namespace set {

namespace {

// Runs f(chunk, worker) for every chunk; worker w takes chunks w, w + threads, ...
template <typename F>
void run_chunks(int chunks, int threads, F&& f) {
  threads = std::max(1, std::min(threads, chunks));
  if (threads == 1) {
    for (int c = 0; c < chunks; ++c) f(c, 0);
    return;
  }
  std::vector<std::exception_ptr> errors(threads);
  auto work = [&](int w) {
    try {
      for (int c = w; c < chunks; c += threads) f(c, w);
    } catch (...) {
      errors[w] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < threads; ++w) pool.emplace_back(work, w);
  work(0);
  for (auto& t : pool) t.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

// Explicit windows: the last row of each and the first row of its episode.
struct Windows {
  std::vector<int64_t> ends;
  std::vector<int64_t> begins;
};

// Every window of some episodes, numbered in episode order and found by number, without a list of
// them: per episode only its first window's last row, its first row and the windows before it.
class WindowIndex {
 public:
  WindowIndex(const DatasetRows& data, const std::vector<int>& episodes, int steps, bool pads) {
    for (int e : episodes) {
      const int64_t b = data.episode_begin(e), first = pads ? b : b + steps - 1, n = data.episode_end(e) - first;
      if (n <= 0) continue;
      first_end_.push_back(first);
      begin_.push_back(b);
      before_.push_back(size_);
      size_ += n;
    }
  }
  int64_t size() const { return size_; }
  // Window k's last row and its episode's first row.
  void at(int64_t k, int64_t& end, int64_t& begin) const {
    const size_t i = static_cast<size_t>(std::upper_bound(before_.begin(), before_.end(), k) - before_.begin()) - 1;
    end = first_end_[i] + (k - before_[i]);
    begin = begin_[i];
  }

 private:
  std::vector<int64_t> first_end_, begin_, before_;
  int64_t size_ = 0;
};

class BatchBuilder {
 public:
  BatchBuilder(const DatasetRows& data, const Normalization& n, int steps) : data_(data), norm_(n), steps_(steps) {}
  // Fills windows [0, count) from the given (end, episode begin) pairs, reading their rows from the
  // data and normalizing them; noise on priv_in if std > 0.
  void build(const std::vector<int64_t>& ends, const std::vector<int64_t>& begins, double noise_std, Rng* noise) {
    const int od = data_.obs_dim, pd = data_.priv_dim, n = static_cast<int>(ends.size());
    obs_b_.resize(static_cast<size_t>(n) * steps_ * od);
    priv_b_.resize(static_cast<size_t>(n) * steps_ * pd);
    target_b_.resize(priv_b_.size());
    raw_obs_.resize(static_cast<size_t>(steps_) * od);
    raw_priv_.resize(static_cast<size_t>(steps_) * pd);
    for (int i = 0; i < n; ++i) {
      const int64_t first = std::max(begins[i], ends[i] - steps_ + 1);
      data_.read_rows(first, ends[i] - first + 1, raw_obs_.data(), raw_priv_.data());
      for (int s = 0; s < steps_; ++s) {
        const int64_t r =
            std::max(begins[i], ends[i] - steps_ + 1 + s) - first;  // oldest row repeats at an episode start
        const size_t w = static_cast<size_t>(i) * steps_ + s;
        for (int k = 0; k < od; ++k) obs_b_[w * od + k] = norm_.obs(k, raw_obs_[r * od + k]);
        for (int k = 0; k < pd; ++k) target_b_[w * pd + k] = norm_.priv(k, raw_priv_[r * pd + k]);
        for (int k = 0; k < pd; ++k)
          priv_b_[w * pd + k] = target_b_[w * pd + k] + (noise_std > 0 ? static_cast<float>(noise_std * noise->normal()) : 0.f);
      }
    }
  }
  WindowBatch chunk(int first, int count) const {
    const size_t o = static_cast<size_t>(first) * steps_;
    return {count, steps_, obs_b_.data() + o * data_.obs_dim, priv_b_.data() + o * data_.priv_dim,
            target_b_.data() + o * data_.priv_dim};
  }

 private:
  const DatasetRows& data_;
  const Normalization& norm_;
  int steps_;
  std::vector<float> raw_obs_, raw_priv_, obs_b_, priv_b_, target_b_;
};

// What a resumed run needs besides the data and the config: everything the loop changes.
struct LoopState {
  int step = 0;  // optimizer steps done
  std::vector<float> params, adam_m, adam_v;
  uint64_t sample_rng = 0, noise_rng = 0;
  double plateau_best = 0;  // the best validation loss that counted as an improvement for the stop rule
  int plateau_count = 0;    // validations since then
  double seconds = 0;       // wall time spent before this process
};

// The plateau stop rule after a validation: true once `patience` validations in a row did not beat
// the last counted improvement by more than min_delta.
bool plateau_reached(const StopConfig& stop, double val_loss, LoopState& state) {
  if (val_loss < state.plateau_best - stop.min_delta) {
    state.plateau_best = val_loss;
    state.plateau_count = 0;
  } else {
    ++state.plateau_count;
  }
  return state.plateau_count >= stop.patience;
}

nlohmann::json progress_json(const TrainProgress& p) {
  return {p.step, p.total_steps, p.train_loss, p.val_loss, p.best_val_loss, p.learning_rate, p.grad_norm, p.seconds};
}

TrainProgress progress_from_json(const nlohmann::json& j) {
  TrainProgress p;
  p.step = j.at(0).get<int>();
  p.total_steps = j.at(1).get<int>();
  p.train_loss = j.at(2).get<double>();
  p.val_loss = j.at(3).get<double>();
  p.best_val_loss = j.at(4).get<double>();
  p.learning_rate = j.at(5).get<double>();
  p.grad_norm = j.at(6).get<double>();
  p.seconds = j.at(7).get<double>();
  return p;
}

// The state as safetensors: the float vectors as tensors, the rest (doubles and 64-bit integers,
// exact in JSON) in the metadata, with the config it belongs to.
void write_state(const std::string& path, const TrainConfig& cfg, const LoopState& s, const TrainResult& r) {
  TensorFile f;
  const auto n = static_cast<int64_t>(s.params.size());
  f.add("params", {n}, s.params.data());
  f.add("adam_m", {n}, s.adam_m.data());
  f.add("adam_v", {n}, s.adam_v.data());
  f.add("best_params", {n}, r.best_params.data());
  nlohmann::json curve = nlohmann::json::array();
  for (const auto& p : r.curve) curve.push_back(progress_json(p));
  f.metadata["train_config"] = cfg.to_json().dump();
  f.metadata["loop"] = nlohmann::json{{"step", s.step},
                                      {"sample_rng", s.sample_rng},
                                      {"noise_rng", s.noise_rng},
                                      {"plateau_best", s.plateau_best},
                                      {"plateau_count", s.plateau_count},
                                      {"seconds", s.seconds},
                                      {"best_val_loss", r.best_val_loss},
                                      {"best_step", r.best_step},
                                      {"curve", curve}}
                           .dump();
  write_safetensors(path, f);
}

void read_state(const std::string& path, const TrainConfig& cfg, size_t param_count, LoopState& s, TrainResult& r) {
  if (!std::filesystem::exists(path)) throw std::invalid_argument("train: no state to resume at " + path);
  const TensorFile f = read_safetensors(path);
  if (f.meta("train_config") != cfg.to_json().dump())
    throw std::invalid_argument("train: " + path + " is the state of a run with another training config");
  const std::vector<int64_t> shape = {static_cast<int64_t>(param_count)};
  auto vec = [&](const std::string& name) {
    const float* d = f.data(name, shape);
    return std::vector<float>(d, d + param_count);
  };
  s.params = vec("params");
  s.adam_m = vec("adam_m");
  s.adam_v = vec("adam_v");
  r.best_params = vec("best_params");
  try {
    const nlohmann::json j = f.meta_json("loop");
    s.step = j.at("step").get<int>();
    s.sample_rng = j.at("sample_rng").get<uint64_t>();
    s.noise_rng = j.at("noise_rng").get<uint64_t>();
    s.plateau_best = j.at("plateau_best").get<double>();
    s.plateau_count = j.at("plateau_count").get<int>();
    s.seconds = j.at("seconds").get<double>();
    r.best_val_loss = j.at("best_val_loss").get<double>();
    r.best_step = j.at("best_step").get<int>();
    r.curve.clear();
    for (const auto& p : j.at("curve")) r.curve.push_back(progress_from_json(p));
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(path + ": bad training state: " + e.what());
  }
  if (s.step < 0 || s.step > cfg.steps || r.curve.size() != static_cast<size_t>(s.step))
    throw FormatError(path + ": bad training state: step " + std::to_string(s.step));
}

}  // namespace

TrainResult train_model(TrainableModel& model, const DatasetRows& data, const TrainConfig& cfg,
                        const std::string& out_path, const ProgressCallback& progress, const TrainControl& control) {
  const auto t0 = std::chrono::steady_clock::now();
  const int steps = model.window_steps(), pd = data.priv_dim;
  if (cfg.batch_size % cfg.chunk_size != 0) throw std::invalid_argument("train: chunk_size must divide batch_size");
  TrainResult result;
  result.split = split_by_episode(data, cfg.val_fraction, cfg.test_fraction, cfg.split_seed);
  if (result.split.val.empty())
    throw std::invalid_argument("train: the dataset has " + std::to_string(data.episodes()) +
                                " episodes, too few for a validation split (val_fraction " + std::to_string(cfg.val_fraction) + ")");
  result.normalization = compute_normalization(data, result.split.train);
  if (cfg.drop_command_inputs)
    for (int k = Observation::kCmd; k < kObsDim; ++k) result.normalization.ignored_obs.push_back(k);  // the 5 cmd inputs
  const WindowIndex train(data, result.split.train, steps, model.pads_episode_start());
  const WindowIndex val_all(data, result.split.val, steps, model.pads_episode_start());
  if (train.size() == 0 || val_all.size() == 0)
    throw std::invalid_argument("train: no episode is long enough for a window of " + std::to_string(steps) + " steps");
  if (train.size() > std::numeric_limits<int>::max())
    throw std::invalid_argument("train: " + std::to_string(train.size()) + " training windows, more than the " +
                                std::to_string(std::numeric_limits<int>::max()) + " a run samples from");
  Windows val;  // every validation window, or an evenly spread subset of val_windows
  const int64_t val_count = std::min<int64_t>(val_all.size(), cfg.val_windows);
  val.ends.resize(static_cast<size_t>(val_count));
  val.begins.resize(val.ends.size());
  for (int64_t i = 0; i < val_count; ++i) {
    const int64_t k = val_all.size() > cfg.val_windows ? i * val_all.size() / cfg.val_windows : i;
    val_all.at(k, val.ends[i], val.begins[i]);
  }

  const int P = static_cast<int>(model.params().total());
  std::vector<float> params = model.init_params(cfg.seed);
  AdamW opt(model.params(), cfg.adamw);
  const int chunks = cfg.batch_size / cfg.chunk_size;
  model.prepare_workers(cfg.threads);
  std::vector<std::vector<float>> chunk_grads(chunks, std::vector<float>(P));
  std::vector<float> grad(P);
  std::vector<double> chunk_loss(chunks);

  BatchBuilder val_batch(data, result.normalization, steps), train_batch(data, result.normalization, steps);
  val_batch.build(val.ends, val.begins, 0.0, nullptr);
  const int nval = static_cast<int>(val.ends.size());
  const int val_chunks = (nval + cfg.chunk_size - 1) / cfg.chunk_size;
  std::vector<double> val_loss(val_chunks);
  auto evaluate = [&]() {
    run_chunks(val_chunks, cfg.threads, [&](int c, int w) {
      const int first = c * cfg.chunk_size, count = std::min(cfg.chunk_size, nval - first);
      val_loss[c] = model.loss(params.data(), val_batch.chunk(first, count), 0.0, 0, 0.0, nullptr, w);
    });
    double sum = 0;
    for (double l : val_loss) sum += l;
    return sum / (static_cast<double>(nval) * model.targets_per_window() * pd);
  };
  {  // the mean predictor: normalized targets predicted as 0
    const WindowBatch all = val_batch.chunk(0, nval);
    double sum = 0;
    const int per = model.targets_per_window();
    for (int i = 0; i < nval; ++i)
      for (int s = steps - per; s < steps; ++s)
        for (int k = 0; k < pd; ++k) sum += std::pow(all.target[(static_cast<size_t>(i) * steps + s) * pd + k], 2);
    result.mean_predictor_val_loss = sum / (static_cast<double>(nval) * per * pd);
  }
  result.initial_val_loss = result.best_val_loss = evaluate();
  result.best_params = params;

  Rng sample_rng(derive_seed("train-windows", cfg.seed, 0)), noise_rng(derive_seed("feedback-noise", cfg.seed, 0));
  LoopState state;
  state.plateau_best = result.best_val_loss;
  int first_step = 0;
  double seconds_before = 0;  // wall time of the run before a resume
  if (control.resume) {
    if (control.state_path.empty()) throw std::invalid_argument("train: resume needs a state path");
    read_state(control.state_path, cfg, params.size(), state, result);
    params = state.params;
    opt.restore(state.adam_m, state.adam_v, state.step);
    sample_rng.set_state(state.sample_rng);
    noise_rng.set_state(state.noise_rng);
    first_step = state.step;
    seconds_before = state.seconds;
    result.plateaued = cfg.stop.patience > 0 && state.plateau_count >= cfg.stop.patience;  // saved as it ended
  }
  auto elapsed = [&] {
    return seconds_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  double last_state_at = elapsed();
  auto save_state = [&](int steps_done) {
    state.step = steps_done;
    state.params = params;
    state.adam_m = opt.first_moment();
    state.adam_v = opt.second_moment();
    state.sample_rng = sample_rng.state();
    state.noise_rng = noise_rng.state();
    state.seconds = elapsed();
    write_state(control.state_path, cfg, state, result);
    last_state_at = state.seconds;
  };
  std::vector<int64_t> ends(cfg.batch_size), begins(cfg.batch_size);
  const double scale = 1.0 / (static_cast<double>(cfg.batch_size) * model.targets_per_window() * pd);
  auto meta = [&](int best_step, double best_val) {
    return nlohmann::json{{"train_config", cfg.to_json()}, {"best_step", best_step}, {"best_val_loss", best_val},
                          {"val_fraction", cfg.val_fraction}, {"test_fraction", cfg.test_fraction},
                          {"split_seed", cfg.split_seed}, {"train_episodes", result.split.train.size()}};
  };
  if (control.resume && result.best_step > 0 && !out_path.empty())  // the best checkpoint as of the state
    model.save(out_path, result.best_params, result.normalization, meta(result.best_step, result.best_val_loss));
  int step = first_step;
  for (; step < cfg.steps && !result.plateaued; ++step) {
    for (int i = 0; i < cfg.batch_size; ++i) {
      train.at(sample_rng.index(static_cast<int>(train.size())), ends[i], begins[i]);
    }
    train_batch.build(ends, begins, cfg.feedback_noise_std, &noise_rng);
    run_chunks(chunks, cfg.threads, [&](int c, int w) {
      std::fill(chunk_grads[c].begin(), chunk_grads[c].end(), 0.f);
      const uint64_t dropout_seed = derive_seed("dropout", cfg.seed, static_cast<uint64_t>(step) * chunks + c);
      chunk_loss[c] = model.loss(params.data(), train_batch.chunk(c * cfg.chunk_size, cfg.chunk_size), model.dropout(),
                                 dropout_seed, scale, chunk_grads[c].data(), w);
    });
    grad = chunk_grads[0];
    double loss = chunk_loss[0];
    for (int c = 1; c < chunks; ++c) {  // fixed order: the same sum for any thread count
      loss += chunk_loss[c];
      for (int i = 0; i < P; ++i) grad[i] += chunk_grads[c][i];
    }
    TrainProgress p;
    p.step = step + 1;
    p.total_steps = cfg.steps;
    p.train_loss = loss * scale;
    p.grad_norm = clip_global_norm(grad.data(), grad.size(), cfg.grad_clip);
    p.learning_rate = warmup_cosine_lr(step, cfg.warmup_steps, cfg.steps, cfg.learning_rate, cfg.min_learning_rate);
    opt.step(params.data(), grad.data(), p.learning_rate);
    if (p.step % cfg.eval_every == 0 || p.step == cfg.steps) {
      p.val_loss = evaluate();
      if (p.val_loss < result.best_val_loss) {
        result.best_val_loss = p.val_loss;
        result.best_step = p.step;
        result.best_params = params;
        if (!out_path.empty()) model.save(out_path, params, result.normalization, meta(p.step, p.val_loss));
      }
      if (cfg.stop.patience > 0) result.plateaued = plateau_reached(cfg.stop, p.val_loss, state);
    }
    p.best_val_loss = result.best_val_loss;
    p.seconds = elapsed();
    result.curve.push_back(p);
    if (progress) progress(p);
    const bool stop = control.stop && control.stop() && p.step < cfg.steps && !result.plateaued;
    if (!control.state_path.empty() &&
        (stop || (control.state_every_steps > 0 && p.step % control.state_every_steps == 0) ||
         (control.state_every_seconds > 0 && p.seconds - last_state_at >= control.state_every_seconds)))
      save_state(p.step);
    if (stop) {
      result.stopped = true;
      ++step;
      break;
    }
  }
  result.steps_done = step;
  if (!out_path.empty() && result.best_step == 0)  // never improved: still leave a usable file
    model.save(out_path, result.best_params, result.normalization, meta(0, result.best_val_loss));
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  result.sequences_per_second = secs > 0 ? static_cast<double>(step - first_step) * cfg.batch_size / secs : 0;
  return result;
}

void write_validation_curve_csv(const std::string& path, const TrainResult& result) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write the validation curve");
  out << "step,val_loss,best_val_loss,train_loss,learning_rate,seconds\n";
  double train_sum = 0;
  int train_steps = 0;
  for (const auto& p : result.curve) {
    train_sum += p.train_loss;
    ++train_steps;
    if (p.val_loss < 0) continue;
    out << p.step << ',' << p.val_loss << ',' << p.best_val_loss << ',' << train_sum / train_steps << ','
        << p.learning_rate << ',' << p.seconds << '\n';
    train_sum = 0;
    train_steps = 0;
  }
}

void write_loss_curve_csv(const std::string& path, const TrainResult& result) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write the loss curve");
  out << "step,train_loss,val_loss,best_val_loss,learning_rate,grad_norm,seconds\n";
  for (const auto& p : result.curve) {
    out << p.step << ',' << p.train_loss << ',';
    if (p.val_loss >= 0) out << p.val_loss;
    out << ',' << p.best_val_loss << ',' << p.learning_rate << ',' << p.grad_norm << ',' << p.seconds << '\n';
  }
}

}  // namespace set
