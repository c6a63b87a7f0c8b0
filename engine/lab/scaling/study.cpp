#include "engine/lab/scaling/study.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "common/output_path.h"
#include "common/progress_bar.h"
#include "common/provenance.h"
#include "engine/lab/evaluation/scenario_run.h"
#include "engine/lab/scaling/weight_file_estimator.h"
#include "engine/lab/training/train_run.h"
#include "engine/robot/config.h"
#include "engine/robot/episode.h"
#include "engine/scenario/scenario.h"
#include "estimator/io/safetensors.h"
#include "estimator/registry/registry.h"

namespace set {

namespace fs = std::filesystem;

TrainConfig apply_study_budget(TrainConfig config, const StudyBudget& budget) {
  config.warmup_steps =
      static_cast<int>(std::lround(static_cast<double>(config.warmup_steps) * budget.steps / config.steps));
  config.eval_every = std::max(1, std::min(config.eval_every, budget.steps / 8));
  config.steps = budget.steps;
  config.stop.patience = budget.patience;
  config.stop.min_delta = budget.patience > 0 ? budget.min_delta : 0;
  config.test_fraction = 0;
  config.threads = budget.threads;
  return config;
}

StudyMethod study_method(const std::string& name, const std::string& label, const std::string& model,
                         const fs::path& file, const fs::path& root, const StudyBudget& budget) {
  StudyMethod m;
  m.name = name;
  m.label = label;
  m.model = model;
  const fs::path relative = file.lexically_relative(root);
  m.source = !relative.empty() && relative.native().rfind("..", 0) != 0 ? relative.generic_string() : file.string();
  m.config = apply_study_budget(read_train_config(file), budget);
  return m;
}

nlohmann::json JobScores::to_json() const {
  nlohmann::json loop = nlohmann::json::array();
  for (const auto& r : in_loop) {
    nlohmann::json whole = nlohmann::json::array(), window = nlohmann::json::array();
    for (const auto& e : r.whole) whole.push_back(squared_errors_json(e));
    for (const auto& e : r.window) window.push_back(squared_errors_json(e));
    loop.push_back({{"task", r.task}, {"falls", r.falls}, {"whole", whole}, {"window", window}});
  }
  return {{"method", method},
          {"size", size},
          {"rows", rows},
          {"steps_done", steps_done},
          {"best_step", best_step},
          {"best_val_loss", best_val_loss},
          {"plateaued", plateaued},
          {"shared_with", shared_with},
          {"teacher_forced", episode_errors_json(teacher_forced)},
          {"autoregressive", episode_errors_json(autoregressive)},
          {"in_loop", loop}};
}

JobScores JobScores::from_json(const nlohmann::json& j) {
  JobScores s;
  s.method = j.at("method").get<std::string>();
  s.size = j.at("size").get<int>();
  s.rows = j.at("rows").get<int64_t>();
  s.steps_done = j.at("steps_done").get<int>();
  s.best_step = j.at("best_step").get<int>();
  s.best_val_loss = j.at("best_val_loss").get<double>();
  s.plateaued = j.at("plateaued").get<bool>();
  s.shared_with = j.at("shared_with").get<std::string>();
  s.teacher_forced = episode_errors_from_json(j.at("teacher_forced"));
  s.autoregressive = episode_errors_from_json(j.at("autoregressive"));
  for (const auto& r : j.at("in_loop")) {
    InLoopScores loop;
    loop.task = r.at("task").get<std::string>();
    loop.falls = r.at("falls").get<int>();
    for (const auto& e : r.at("whole")) loop.whole.push_back(squared_errors_from_json(e));
    for (const auto& e : r.at("window")) loop.window.push_back(squared_errors_from_json(e));
    s.in_loop.push_back(std::move(loop));
  }
  return s;
}

namespace {

nlohmann::json read_json_file(const fs::path& file) {
  std::ifstream in(file);
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(file.string() + ": not valid JSON (" + e.what() + ")");
  }
}

// Written beside and renamed into place: a reader never sees half a file.
void write_json_file(const fs::path& file, const nlohmann::json& j) {
  fs::path tmp = file;
  tmp += ".tmp";
  {
    std::ofstream out(tmp);
    out << j.dump(1) << "\n";
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, file);
}

// The config as it shapes the weights: the thread count does not.
nlohmann::json config_identity(const TrainConfig& config) {
  nlohmann::json j = config.to_json();
  j.erase("threads");
  return j;
}

fs::path scenario_file(const fs::path& root, const std::string& task) {
  return root / "configs" / "scenarios" / (task + ".json");
}

ScenarioRunSpec in_loop_spec(const fs::path& root, const std::string& task, const InLoopSpec& in_loop) {
  ScenarioRunSpec spec;
  spec.engine = load_engine_config(root);
  spec.policy = policy_config_for(spec.engine);
  spec.source = scenario_file(root, task).string();
  spec.scenario = read_scenario_json(spec.source);
  spec.task = task;
  spec.trials = in_loop.trials;
  spec.seed = in_loop.seed;
  return spec;
}

}  // namespace

Study::Study(StudyOptions options, std::vector<StudyMethod> methods, const nlohmann::json& settings)
    : options_(std::move(options)), methods_(std::move(methods)) {
  if (options_.data.empty()) throw std::invalid_argument("no dataset given");
  if (methods_.empty()) throw std::invalid_argument("no method to train");
  try {
    check_output_folder(options_.out);
  } catch (const OutputPathError& e) {
    throw std::invalid_argument(e.what());
  }
  data_ = open_training_data(options_.data);
  std::vector<int64_t> rows;
  for (const auto& s : data_.sources) {
    if (!s.driver.empty() && s.driver != "truth")
      throw std::invalid_argument(s.dir.string() + " holds data collected with " + s.driver +
                                  " driving: a study trains and scores on truth-driven data (collect's default "
                                  "--driver truth)");
    rows.push_back(s.rows);
  }
  skill_ = skill_rows(options_.data, rows);
  const int episodes = data_.dataset.episodes();
  const int test = options_.test_episodes > 0 ? options_.test_episodes : default_test_episodes(episodes);
  if (test >= episodes)
    throw std::invalid_argument(std::to_string(test) + " test episodes asked for, the data has " +
                                std::to_string(episodes) + ": some must be left to train on");
  draw_ = draw_study_episodes(episodes, test, options_.seed);

  shared_with_.assign(methods_.size(), -1);
  for (size_t i = 0; i < methods_.size(); ++i)
    for (size_t j = 0; j < i && shared_with_[i] < 0; ++j)
      if (shared_with_[j] < 0 &&
          trainable_kind(methods_[i].model)->trains_as == trainable_kind(methods_[j].model)->trains_as &&
          config_identity(methods_[i].config) == config_identity(methods_[j].config))
        shared_with_[i] = static_cast<int>(j);

  if (options_.in_loop.trials > 0 && options_.in_loop.tasks.empty())  // the data's tasks, in order
    for (const auto& t : data_.dataset.episode_tasks)
      if (std::find(options_.in_loop.tasks.begin(), options_.in_loop.tasks.end(), t) == options_.in_loop.tasks.end())
        options_.in_loop.tasks.push_back(t);
  if (options_.in_loop.trials == 0) options_.in_loop.tasks.clear();
  for (const auto& task : options_.in_loop.tasks) {
    std::error_code ec;
    if (!fs::is_regular_file(scenario_file(options_.root, task), ec))
      throw std::invalid_argument("no scenario for the in-loop task '" + task + "' (" +
                                  scenario_file(options_.root, task).string() + " is missing)");
    trial_scenarios(in_loop_spec(options_.root, task, options_.in_loop));
  }

  nlohmann::json recorded = settings;
  recorded["format"] = "set-inspector study 1";
  nlohmann::json datasets = nlohmann::json::array();
  for (const auto& s : data_.sources)
    datasets.push_back({{"dir", s.dir.generic_string()}, {"hash", s.hash}, {"episodes", s.episodes}, {"rows", s.rows}});
  recorded["datasets"] = datasets;
  recorded["test_episodes"] = draw_.test;
  recorded["seed"] = options_.seed;
  recorded["budget"] = {{"steps", options_.budget.steps},
                        {"patience", options_.budget.patience},
                        {"min_delta", options_.budget.min_delta}};
  nlohmann::json scenarios = nlohmann::json::object();  // what the trials play, and the policy that plays it
  for (const auto& task : options_.in_loop.tasks)
    scenarios[task] = fnv1a_hex(hash_file(scenario_file(options_.root, task)));
  recorded["in_loop"] = {{"tasks", options_.in_loop.tasks},
                         {"trials", options_.in_loop.trials},
                         {"seed", options_.in_loop.seed},
                         {"scenario_hashes", scenarios},
                         {"policy_config_hash", options_.in_loop.trials > 0 ? policy_config_hash(options_.root) : ""}};
  nlohmann::json methods_json = nlohmann::json::object();
  for (const auto& m : methods_) methods_json[m.name] = {{"model", m.model}, {"config", config_identity(m.config)}};
  recorded["methods"] = methods_json;

  recorded_ = std::move(recorded);
}

void Study::check_sizes(const std::vector<int>& sizes) const {
  const int pool = static_cast<int>(draw_.pool.size());
  for (int n : sizes) {
    if (n > pool)
      throw std::invalid_argument("size " + std::to_string(n) + " is more than the " + std::to_string(pool) +
                                  " training episodes the data holds (" + std::to_string(data_.dataset.episodes()) +
                                  " episodes, " + std::to_string(draw_.test.size()) + " held out for testing)");
    if (n < 3)
      throw std::invalid_argument("size " + std::to_string(n) +
                                  ": a size needs at least 3 episodes (training and validation episodes)");
  }
}

fs::path Study::job_file(const std::string& method, int size) const {
  return options_.out / "jobs" / (method + "-" + std::to_string(size) + ".json");
}

fs::path Study::weight_file(const std::string& method, int size) const {
  return options_.out / "jobs" / (method + "-" + std::to_string(size) + ".safetensors");
}

fs::path Study::subset_dir(int size) const { return options_.out / "subsets" / std::to_string(size); }

void Study::log(const std::string& line) const {
  if (options_.log) options_.log(line);
}

double Study::now() const {
  if (options_.clock) return options_.clock();
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void Study::write_subset(int size) const {
  const std::vector<int> episodes = draw_.training(size);
  const fs::path dir = subset_dir(size);
  std::error_code ec;
  if (fs::exists(dir / "meta.json", ec)) {
    const nlohmann::json meta = read_json_file(dir / "meta.json");
    if (meta.value("study_episodes", nlohmann::json()) == nlohmann::json(episodes)) return;
    fs::remove_all(dir);
  }
  Dataset subset = dataset_of_episodes(data_.dataset, episodes);
  const std::string hash = data_.policy_config_hash();
  nlohmann::json sources = nlohmann::json::array();
  for (const auto& s : data_.sources) sources.push_back(s.to_json());
  subset.meta = {{"driver", "truth"}, {"study_episodes", episodes}, {"sources", sources}};
  if (!hash.empty() && hash != "mixed") subset.meta["policy_config_hash"] = hash;
  bool one_task = !data_.sources.empty();
  for (const auto& s : data_.sources) one_task = one_task && s.task == data_.sources.front().task;
  if (one_task) subset.meta["task"] = data_.sources.front().task;
  if (!data_.sources.empty()) subset.meta["git_revision"] = data_.sources.front().git_revision;
  fs::path tmp = dir;
  tmp += ".tmp";
  fs::remove_all(tmp, ec);
  save_dataset(tmp, subset);
  fs::rename(tmp, dir);
}

void Study::record_settings() const {
  const fs::path file = options_.out / "study.json";
  std::error_code ec;
  if (fs::exists(file, ec)) {
    const nlohmann::json there = read_json_file(file);
    std::string differ;
    for (auto it = recorded_.begin(); it != recorded_.end(); ++it)
      if (!there.contains(it.key()) || there.at(it.key()) != it.value())
        differ += (differ.empty() ? "" : ", ") + it.key();
    for (auto it = there.begin(); it != there.end(); ++it)
      if (!recorded_.contains(it.key())) differ += (differ.empty() ? "" : ", ") + it.key();
    if (!differ.empty())
      throw std::invalid_argument(options_.out.string() + " holds a study with other settings (" + differ +
                                  "): give another output folder, or remove it to start again");
  } else {
    fs::create_directory(options_.out, ec);
    if (ec) throw std::invalid_argument("cannot create " + options_.out.string() + ": " + ec.message());
    write_json_file(file, recorded_);
  }
  fs::create_directories(options_.out / "jobs");
  fs::create_directories(options_.out / "subsets");
}

bool Study::run(const std::vector<int>& sizes, std::vector<std::vector<JobScores>>& scores) {
  check_sizes(sizes);
  record_settings();
  scores.assign(sizes.size(), std::vector<JobScores>(methods_.size()));
  const int total = static_cast<int>(sizes.size() * methods_.size());
  double steps_left = 0;  // of the trainings still to run, for the ETA
  for (int n : sizes)
    for (size_t m = 0; m < methods_.size(); ++m) {
      std::error_code ec;
      if (shared_with_[m] < 0 && !fs::exists(job_file(methods_[m].name, n), ec) &&
          !fs::exists(weight_file(methods_[m].name, n), ec))
        steps_left += methods_[m].config.steps;
    }
  started_ = now();
  steps_done_here_ = 0;
  int index = 0;
  for (size_t s = 0; s < sizes.size(); ++s)
    for (size_t m = 0; m < methods_.size(); ++m) {
      ++index;
      if (options_.stop && options_.stop()) return false;
      const StudyMethod& method = methods_[m];
      const std::string progress = "job " + std::to_string(index) + "/" + std::to_string(total) + " (" + method.name +
                                   ", " + std::to_string(sizes[s]) + " episodes)";
      std::error_code ec;
      if (fs::exists(job_file(method.name, sizes[s]), ec)) {
        scores[s][m] = JobScores::from_json(read_json_file(job_file(method.name, sizes[s])));
        log(progress + ": finished before, skipped");
        continue;
      }
      if (shared_with_[m] >= 0) {
        JobScores shared = scores[s][shared_with_[m]];
        shared.method = method.name;
        shared.shared_with = methods_[shared_with_[m]].name;
        write_json_file(job_file(method.name, sizes[s]), shared.to_json());
        scores[s][m] = std::move(shared);
        log(progress + ": the same training as " + methods_[shared_with_[m]].name);
        continue;
      }
      if (!run_job(method, sizes[s], progress, steps_left, scores[s][m])) return false;
    }
  return true;
}

bool Study::run_job(const StudyMethod& method, int size, const std::string& progress, double& steps_left,
                    JobScores& scores) {
  const fs::path weights = weight_file(method.name, size);
  std::error_code ec;
  write_subset(size);
  if (!fs::exists(weights, ec)) {
    TrainRunOptions run;
    run.model = method.model;
    run.data = {subset_dir(size)};
    run.out = weights;
    run.config = method.config;
    run.root = options_.root;
    run.resume = fs::exists(training_state_path(weights), ec);
    if (run.resume) {  // the state's own thread count: the bits do not depend on it, the state check does
      const nlohmann::json state_config =
          nlohmann::json::parse(read_safetensors(training_state_path(weights)).meta("train_config"));
      run.config.threads = state_config.value("threads", run.config.threads);
    }
    run.stop = options_.stop;
    run.warn = [this](const std::string& w) { log("note: " + w); };
    int last_step = -1;
    run.progress = [&](const TrainProgress& p) {
      if (last_step < 0) last_step = p.step - 1;
      steps_done_here_ += p.step - last_step;
      steps_left -= p.step - last_step;
      last_step = p.step;
      if (p.val_loss < 0) return;
      const double elapsed = now() - started_;
      char text[200];
      std::snprintf(
          text, sizeof text, ": step %d/%d, val %.5f, best %.5f; study ETA %s", p.step, p.total_steps, p.val_loss,
          p.best_val_loss,
          steps_done_here_ > 0 ? format_duration(std::max(0.0, steps_left) * elapsed / steps_done_here_).c_str() : "?");
      log(progress + text);
    };
    log(progress + (run.resume ? ": resuming its training" : ": training") + " (" +
        std::to_string(method.config.steps) + " steps)");
    const TrainRunResult r = run_training(run);
    if (r.stopped) {
      log(progress + ": stopped at step " + std::to_string(r.train.steps_done) + ", its state kept for the re-run");
      return false;
    }
    if (last_step >= 0) steps_left -= method.config.steps - last_step;  // a plateau stop leaves steps unrun
  }
  const TensorFile file = read_safetensors(weights);
  const nlohmann::json summary = file.meta_json("train_summary");
  scores = JobScores();
  scores.method = method.name;
  scores.size = size;
  scores.best_step = summary.at("best_step").get<int>();
  scores.best_val_loss = summary.at("best_val_loss").get<double>();
  scores.plateaued = summary.contains("plateau_stop_step");
  scores.steps_done = scores.plateaued ? summary.at("plateau_stop_step").get<int>() : method.config.steps;
  const std::vector<int> training = draw_.training(size);
  for (int e : training) scores.rows += data_.dataset.episode_length(e);

  log(progress + ": scoring on " + std::to_string(draw_.test.size()) + " test episodes");
  const EstimatorKind* kind = trainable_kind(method.model);
  std::unique_ptr<Estimator> estimator = kind->make({options_.root, weights, method.name});
  scores.teacher_forced = episode_errors(*estimator, data_.dataset, draw_.test, FeedbackMode::TeacherForced, skill_);
  scores.autoregressive = episode_errors(*estimator, data_.dataset, draw_.test, FeedbackMode::Autoregressive, skill_);
  if (options_.in_loop.trials > 0) {
    const std::string name = weight_file_estimator(method.model, weights);
    for (const auto& task : options_.in_loop.tasks) {
      ScenarioRunSpec spec = in_loop_spec(options_.root, task, options_.in_loop);
      spec.estimators = {name};
      spec.driver = name;
      log(progress + ": " + std::to_string(spec.trials) + " " + task + " trials in the loop");
      InLoopScores loop;
      loop.task = task;
      for (const TrialLog& t : run_scenario_trials(spec, options_.budget.threads)) {
        loop.whole.push_back(t.estimators.at(0).whole);
        loop.window.push_back(t.estimators.at(0).window);
        loop.falls += t.fell ? 1 : 0;
      }
      scores.in_loop.push_back(std::move(loop));
    }
  }
  write_json_file(job_file(method.name, size), scores.to_json());
  jobs_run_.push_back(method.name + "-" + std::to_string(size));
  // Read back: a job just run and one read from its file give the same numbers.
  scores = JobScores::from_json(read_json_file(job_file(method.name, size)));
  log(progress + ": done");
  return true;
}

}  // namespace set
