#include "engine/lab/training/walk_train_run.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "common/config_reader.h"
#include "common/json_text.h"
#include "common/text.h"
#include "estimator/io/safetensors.h"
#include "rl/ppo_checkpoint.h"

namespace set {

namespace fs = std::filesystem;

nlohmann::json RlWalkConfig::to_json() const {
  return {{"trainer", trainer.to_json()},
          {"env", env.to_json()},
          {"iterations", iterations},
          {"checkpoint_seconds", checkpoint_seconds}};
}

RlWalkConfig parse_rl_walk_config(const nlohmann::json& json, const std::string& file) {
  ConfigReader r(json, file);
  RlWalkConfig c;
  r.child("trainer");  // marks it read (an error naming the file when missing); parsed whole below
  c.trainer = parse_ppo_trainer_config(json.at("trainer"), file + " (trainer)");
  c.env = r.section("env", [](ConfigReader& e) { return read_walk_env_config(e); });
  r.read("iterations", c.iterations, 1, 100'000'000);
  r.read("checkpoint_seconds", c.checkpoint_seconds, 1.0, 1e6);
  r.finish();
  return c;
}

RlWalkConfig read_rl_walk_config(const fs::path& file) {
  ConfigReader probe = ConfigReader::from_file(file);  // file-named errors for a missing file or bad JSON
  std::ifstream in(file);
  return parse_rl_walk_config(parse_json(in), file.string());
}

std::string walk_curve_header() {
  std::string h =
      "iteration,env_steps,mean_return,mean_episode_length,episodes_in_window,vx_rmse,vy_rmse,yaw_rate_rmse,"
      "mean_reward,kl,value_loss,entropy,action_std,learning_rate";
  for (const auto& name : walk_reward_names()) h += ",r_" + name;
  return h + ",command_scale,steps_per_second,wall_seconds";
}

void write_walk_policy(const PpoTrainer& trainer, const RlWalkConfig& config, const fs::path& file) {
  TensorFile f;
  const ActorCritic& model = trainer.model();
  for (const auto& t : model.layout().params.tensors())
    if (t.name.rfind("actor.", 0) == 0) f.add(t.name, t.shape, model.params().data() + t.offset);
  const RunningNormalizer& norm = trainer.normalizer();
  const int dim = model.config().obs_dim;
  std::vector<float> mean(dim, 0.f), std(dim, 1.f);
  const std::vector<double> var = norm.variance();
  for (int i = 0; i < dim && i < norm.dim(); ++i) {
    mean[i] = static_cast<float>(norm.mean()[i]);
    std[i] = static_cast<float>(std::sqrt(var[i]));
  }
  f.add("normalizer.mean", {dim}, mean.data());
  f.add("normalizer.std", {dim}, std.data());
  f.metadata["format"] = "set-inspector-rl-policy";
  f.metadata["config"] = config.to_json().dump();
  f.metadata["normalizer"] = norm.to_json().dump();
  f.metadata["normalized"] = config.trainer.normalize_observations ? "true" : "false";
  f.metadata["obs_dim"] = std::to_string(dim);
  f.metadata["act_dim"] = std::to_string(model.config().act_dim);
  f.metadata["observations"] = walk_observations_name(config.env.io.observations);
  f.metadata["iteration"] = std::to_string(trainer.iteration());
  write_safetensors(file, f);
}

TrainingCurve read_walk_curve(const fs::path& file, const std::string& name) {
  std::ifstream in(file);
  std::string line;
  if (!in || !std::getline(in, line)) throw RlRunError(file.string() + ": cannot read the curve");
  if (line != walk_curve_header()) throw RlRunError(file.string() + ": not a walking run's curve (its header differs)");
  std::vector<std::string> columns;
  for (std::stringstream h(line); std::getline(h, line, ',');) columns.push_back(line);
  auto column = [&](const char* name) {
    return static_cast<size_t>(std::find(columns.begin(), columns.end(), name) - columns.begin());
  };
  const size_t steps = column("env_steps"), ret = column("mean_return"), vx = column("vx_rmse"), vy = column("vy_rmse");
  TrainingCurve c;
  c.name = name;
  int row = 1;
  while (std::getline(in, line)) {
    ++row;
    std::vector<double> v;
    std::stringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) {
      try {
        v.push_back(std::stod(cell));
      } catch (const std::exception&) {
        throw RlRunError(file.string() + ": row " + std::to_string(row) + ": '" + cell + "' is not a number");
      }
    }
    if (v.size() != columns.size())
      throw RlRunError(file.string() + ": row " + std::to_string(row) + " has " + std::to_string(v.size()) +
                       " cells, the header " + std::to_string(columns.size()));
    c.steps.push_back(v[steps]);
    c.mean_return.push_back(v[ret]);
    c.vx_rmse.push_back(v[vx]);
    c.vy_rmse.push_back(v[vy]);
  }
  return c;
}

namespace {

struct RunFiles {
  fs::path checkpoint, run_json, policy, curve;
  explicit RunFiles(const fs::path& out)
      : checkpoint(out / "checkpoint.safetensors"),
        run_json(out / "run.json"),
        policy(out / "policy.safetensors"),
        curve(out / "curve.csv") {}
};

void write_text_atomically(const fs::path& file, const std::string& text) {
  const fs::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out.good()) throw RlRunError("cannot write " + tmp.string());
  }
  fs::rename(tmp, file);
}

// The curve's header and its rows up to iteration (inclusive).
std::string curve_up_to(const fs::path& file, int iteration) {
  std::ifstream in(file);
  std::string text = walk_curve_header() + "\n", line;
  if (!in) return text;
  std::getline(in, line);
  if (line != walk_curve_header()) throw RlRunError(file.string() + ": not this run's curve (its header differs)");
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const int it = std::atoi(line.c_str());
    if (it >= 1 && it <= iteration) text += line + "\n";
  }
  return text;
}

std::string curve_row(const RlWalkProgress& p, const std::vector<double>& terms, double command_scale) {
  const IterationStats& s = p.stats;
  std::ostringstream row;
  row.precision(6);
  row << s.iteration << ',' << s.env_steps << ',' << s.mean_episode_return << ',' << s.mean_episode_length << ','
      << s.episodes_in_window << ',' << p.vx_rmse << ',' << p.vy_rmse << ',' << p.yaw_rate_rmse << ',' << s.mean_reward
      << ',' << s.ppo.kl << ',' << s.ppo.value_loss << ',' << s.ppo.entropy << ',' << s.action_std << ','
      << s.ppo.learning_rate;
  for (double t : terms) row << ',' << t;
  row << ',' << command_scale;
  row.precision(2);
  row << std::fixed << ',' << s.steps_per_second << ',' << p.wall_seconds;
  return row.str();
}

// DIR/run.lock holds the pid of the process training there; a second one is refused while that
// process lives (a stale lock of a dead process is taken over).
class RunLock {
 public:
  explicit RunLock(const fs::path& dir) : file_(dir / "run.lock") {
    std::ifstream in(file_);
    long pid = 0;
    if (in >> pid && pid > 0 && pid != getpid() && kill(static_cast<pid_t>(pid), 0) == 0)
      throw RlRunError(dir.string() + " is in use by process " + std::to_string(pid) + " (run.lock)");
    std::ofstream(file_, std::ios::trunc) << getpid() << "\n";
  }
  ~RunLock() {
    std::error_code ec;
    fs::remove(file_, ec);
  }
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

 private:
  fs::path file_;
};

}  // namespace

RlWalkResult run_rl_walk_training(const RlWalkRunOptions& o) {
  const RunFiles files(o.out);
  if (!o.resume && fs::exists(files.checkpoint))
    throw RlRunError(o.out.string() + " already holds a run (checkpoint.safetensors): --resume continues it, or "
                     "choose another --out");
  if (o.resume && !o.init_from.empty())
    throw RlRunError("--init-from starts a new run from another run's weights; --resume continues this one: not both");
  if (o.resume && !fs::exists(files.checkpoint))
    throw RlRunError(files.checkpoint.string() + " does not exist: nothing to resume (drop --resume to start)");

  std::error_code ec;
  const fs::path parent = o.out.has_parent_path() ? o.out.parent_path() : fs::path(".");
  if (!fs::is_directory(o.out) && !fs::is_directory(parent))
    throw RlRunError("--out: cannot write " + o.out.string() + ": " + parent.string() + " does not exist");
  fs::create_directory(o.out, ec);  // one level: a missing parent is a typo, not a request
  if (ec || !fs::is_directory(o.out)) throw RlRunError("--out: cannot make the run folder " + o.out.string());

  const RunLock lock(o.out);
  const RlWalkConfig& config = o.config;
  PpoTrainer trainer(config.trainer,
                     [&](int) { return std::make_unique<WalkEnv>(o.engine, config.env); });

  double wall_before = 0;  // of the run before this process
  nlohmann::json init_from;  // null: from scratch
  if (!o.init_from.empty()) {
    const fs::path source = fs::is_directory(o.init_from) ? o.init_from / "checkpoint.safetensors" : o.init_from;
    if (!fs::exists(source)) throw RlRunError("--init-from: " + source.string() + " does not exist");
    try {
      const int iteration = warm_start_from_ppo_checkpoint(trainer, source);
      init_from = {{"checkpoint", source.string()}, {"iteration", iteration}};
    } catch (const FormatError& e) {
      throw RlRunError(std::string("--init-from: ") + e.what());
    }
  }
  if (o.resume) {
    nlohmann::json run;
    try {
      std::ifstream in(files.run_json);
      if (!in) throw RlRunError(files.run_json.string() + " is missing: cannot resume");
      run = parse_json(in);
      wall_before = run.at("wall_seconds").get<double>();
      if (run.contains("init_from")) init_from = run.at("init_from");
      const nlohmann::json& was = run.at("config").at("env");
      const nlohmann::json now = config.env.to_json();
      if (was != now) {
        std::vector<std::string> keys;  // the top-level keys that differ, with the run's value
        for (const auto& [key, value] : now.items())
          if (!was.contains(key) || was.at(key) != value)
            keys.push_back(key + " (the run's " + (was.contains(key) ? was.at(key).dump() : "none") + ", now " +
                           value.dump() + ")");
        throw RlRunError(o.out.string() + ": the checkpoint was written with another env config: " + join(keys, "; ") +
                         " (resume with the flags and config the run started with)");
      }
    } catch (const nlohmann::json::exception& e) {
      throw RlRunError(files.run_json.string() + ": " + e.what());
    }
    try {
      load_ppo_checkpoint(trainer, files.checkpoint);
    } catch (const FormatError& e) {
      throw RlRunError(std::string("cannot resume: ") + e.what());
    }
    if (run.at("iteration").get<int>() != trainer.iteration())
      throw RlRunError(files.run_json.string() + " is not the checkpoint's (iteration " +
                       std::to_string(run.at("iteration").get<int>()) + " against " +
                       std::to_string(trainer.iteration()) + ")");
    if (trainer.iteration() >= config.iterations)
      throw RlRunError("the checkpoint is at iteration " + std::to_string(trainer.iteration()) +
                       ", the run asks for " + std::to_string(config.iterations) + ": nothing left to do");
  }
  write_text_atomically(files.curve, curve_up_to(files.curve, o.resume ? trainer.iteration() : 0));
  std::ofstream curve(files.curve, std::ios::app);

  const auto start = std::chrono::steady_clock::now();
  auto wall = [&] { return wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  auto checkpoint = [&] {
    save_ppo_checkpoint(trainer, files.checkpoint);
    write_walk_policy(trainer, config, files.policy);
    curve.flush();
    plot_training_curves(o.out / "curve.png",
                         {read_walk_curve(files.curve, walk_observations_name(config.env.io.observations))},
                         "PPO training of the walking policy (" + o.out.filename().string() + ")");
    nlohmann::json run = {{"config", config.to_json()}, {"iteration", trainer.iteration()}, {"wall_seconds", wall()}};
    if (!init_from.is_null()) run["init_from"] = init_from;
    write_text_atomically(files.run_json, run.dump(2) + "\n");
  };

  RlWalkResult result;
  double last_checkpoint = wall();
  const int N = config.trainer.num_envs;
  const size_t terms = walk_reward_names().size();
  while (trainer.iteration() < config.iterations) {
    RlWalkProgress p;
    p.stats = trainer.run_iteration();
    p.total_iterations = config.iterations;
    WalkEnv::Tally sum;
    sum.terms.assign(terms, 0.0);
    for (int e = 0; e < N; ++e) {
      const WalkEnv::Tally t = static_cast<WalkEnv&>(trainer.env(e)).take_tally();
      sum.steps += t.steps;
      sum.vx_sq += t.vx_sq;
      sum.vy_sq += t.vy_sq;
      sum.yaw_sq += t.yaw_sq;
      for (size_t i = 0; i < terms; ++i) sum.terms[i] += t.terms[i];
    }
    const double n = std::max<long long>(1, sum.steps);
    p.vx_rmse = std::sqrt(sum.vx_sq / n);
    p.vy_rmse = std::sqrt(sum.vy_sq / n);
    p.yaw_rate_rmse = std::sqrt(sum.yaw_sq / n);
    for (double& t : sum.terms) t /= n;
    double level = 0;
    for (int e = 0; e < N; ++e) level += static_cast<WalkEnv&>(trainer.env(e)).command_scale() / N;
    p.wall_seconds = wall();
    curve << curve_row(p, sum.terms, level) << '\n' << std::flush;
    result.stopped = trainer.iteration() < config.iterations && o.stop && o.stop();
    if (result.stopped || trainer.iteration() == config.iterations ||
        p.wall_seconds - last_checkpoint >= config.checkpoint_seconds) {
      checkpoint();
      last_checkpoint = p.wall_seconds;
      p.checkpointed = true;
    }
    result.last = p;
    if (o.progress) o.progress(p);
    if (result.stopped) break;
  }
  result.iterations = trainer.iteration();
  result.env_steps = result.last.stats.env_steps;
  result.wall_seconds = wall();
  return result;
}

}  // namespace set
