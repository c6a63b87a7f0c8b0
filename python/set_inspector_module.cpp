// `import set_inspector`: the simulator, the estimators and the evaluation from Python (pybind11).
//   Episode         one trial of a scenario stepped tick by tick: reset(), step(), command(),
//                   skill(), push(), truth(); Gymnasium's reset/step shape without gymnasium
//   register_estimator(name, make)   a Python estimator as a kind of the registry: made by name
//                   everywhere (Episode, run_scenario), driving the policy or in shadow
//   load_dataset(dir)  a dataset `collect` wrote, as memory-mapped numpy arrays and its meta
//   run_scenario(...)  `eval --scenario`'s trials in C++, its results as a dict
// Errors raise Python exceptions carrying the project's message. Stepping releases the GIL; a
// Python estimator takes it back for its own call. docs/python.md says more.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/paths.h"
#include "engine/lab/evaluation/eval_results.h"
#include "engine/lab/evaluation/paper_suite.h"
#include "engine/lab/evaluation/scenario_run.h"
#include "engine/policy/learned_walk.h"
#include "engine/robot/estimator_factory.h"
#include "engine/scenario/apply.h"
#include "estimator/registry/registry.h"
#include "estimator/torch/torch_estimator.h"

namespace py = pybind11;

namespace set::python {

namespace fs = std::filesystem;

py::array_t<double> array_of(const double* values, size_t n) {
  py::array_t<double> a(static_cast<py::ssize_t>(n));
  std::copy(values, values + n, a.mutable_data());
  return a;
}
py::array_t<double> array_of(const Privileged& p) {
  const auto v = p.as_array();
  return array_of(v.data(), v.size());
}

nlohmann::json dict_to_json(const py::handle& object) {
  return nlohmann::json::parse(py::str(py::module_::import("json").attr("dumps")(object)).cast<std::string>());
}
py::object json_to_python(const nlohmann::json& json) { return py::module_::import("json").attr("loads")(json.dump()); }

// What run_scenario and Episode are made from: a scenario by name or file, the estimators, the
// driver, the seed, the condition and the policy, as `eval --scenario` reads them.
ScenarioRunSpec make_spec(const std::string& scenario, const std::vector<std::string>& estimators,
                          const std::string& driver, uint64_t seed, const std::string& condition,
                          const std::string& policy) {
  const fs::path root = default_root();
  ScenarioRunSpec spec;
  spec.engine = load_engine_config(root);
  if (condition == "stress")
    spec.engine = stressed(spec.engine, paper_config(root));
  else if (condition != "nominal")
    throw std::invalid_argument("condition: '" + condition + "' is not nominal or stress");
  spec.condition = condition;
  spec.policy = policy_config_for(spec.engine);
  spec.policy_name = policy;
  if (policy != "model") spec.policy.learned_walk = load_learned_walk(learned_policy_file(root, policy));
  const fs::path file = resolve_scenario(scenario, root);
  spec.source = file.string();
  spec.scenario = read_scenario_json(file);
  spec.task = scenario_task_name(spec.scenario, file);
  if (estimators.empty()) throw std::invalid_argument("estimators: give at least one");
  for (const auto& name : estimators) parse_estimator_name(name);  // an unknown name fails here
  spec.estimators = estimators;
  spec.driver = driver.empty() ? estimators.front() : driver;
  if (std::find(estimators.begin(), estimators.end(), spec.driver) == estimators.end())
    throw std::invalid_argument("driver: '" + spec.driver + "' is not among the estimators");
  spec.seed = seed;
  return spec;
}

// One trial of a scenario, as eval --scenario runs trial `index` for the seed: the same episode,
// the same estimators, the same requests at the same ticks.
class PyEpisode {
 public:
  PyEpisode(const std::string& scenario, std::vector<std::string> estimators, const std::string& driver, uint64_t seed,
            int index, const std::string& condition, const std::string& policy)
      : spec_(make_spec(scenario, estimators, driver, seed, condition, policy)), index_(index) {}

  py::tuple reset(std::optional<uint64_t> seed, std::optional<int> index) {
    if (seed) spec_.seed = *seed;
    if (index) index_ = *index;
    {
      py::gil_scoped_release release;
      trial_.script = trial_scenario(spec_.scenario, spec_.source, spec_.policy.command_range, spec_.seed, index_);
      EngineConfig engine = spec_.engine;
      if (trial_.script.randomization) engine.randomization.enabled = *trial_.script.randomization;
      trial_.player.reset();
      trial_.episode = std::make_unique<Episode>(engine, spec_.policy);
      add_estimators(*trial_.episode, spec_.estimators, engine.root);
      trial_.episode->set_driver(static_cast<int>(std::find(spec_.estimators.begin(), spec_.estimators.end(), spec_.driver) -
                                            spec_.estimators.begin()));
      trial_.player = std::make_unique<ScenarioPlayer>(*trial_.episode, trial_.script, spec_.estimators);
      trial_.player->reset();
    }
    py::dict info;
    info["seed"] = trial_.script.seed;
    info["duration"] = trial_.script.duration;
    info["estimators"] = spec_.estimators;
    info["driver"] = spec_.driver;
    return py::make_tuple(py::none(), info);
  }

  // One estimator tick: (tick, reward 0, terminated: the scenario is over, truncated: False, info).
  py::tuple step() {
    check_reset();
    bool row = false;
    {
      py::gil_scoped_release release;
      const double dt = trial_.episode->policy().dt();
      while (!over(dt) && !row) {
        trial_.player->apply_due();
        row = trial_.episode->tick();
      }
    }
    py::dict info;
    info["diverged"] = trial_.episode->diverged();
    info["last_event"] = trial_.player->last_event();
    return py::make_tuple(row ? tick_dict() : py::object(py::none()), 0.0, over(trial_.episode->policy().dt()), false, info);
  }

  py::dict request(const py::dict& event) {
    check_reset();
    const Request r = request_from_json(dict_to_json(event), spec_.policy.command_range, "request: ");
    const Applied a = apply(*trial_.episode, r, spec_.estimators);
    py::dict out;
    out["outcome"] = a.outcome == Outcome::Applied ? "applied" : a.outcome == Outcome::Clamped ? "clamped" : "refused";
    out["text"] = a.text;
    out["reason"] = a.reason;
    return out;
  }

  py::array_t<double> truth() {
    check_reset();
    return array_of(trial_.episode->sim().truth());
  }
  double time() {
    check_reset();
    return trial_.player->scenario_time();
  }

 private:
  void check_reset() const {
    if (!trial_.episode) throw std::logic_error("Episode: call reset() first");
  }
  bool over(double dt) const { return trial_.player->scenario_time() >= trial_.script.duration - 0.5 * dt; }

  py::dict tick_dict() const {
    const TelemetryRow& r = trial_.episode->last_row();
    py::dict tick;
    tick["time"] = trial_.player->scenario_time();
    tick["o"] = array_of(r.observation.values.data(), r.observation.values.size());
    tick["truth"] = array_of(r.truth);
    py::dict estimates;
    for (size_t i = 0; i < spec_.estimators.size(); ++i)
      estimates[py::str(spec_.estimators[i])] = array_of(r.estimates[i]);
    tick["estimates"] = estimates;
    tick["command"] = py::make_tuple(r.command.vx, r.command.vy, r.command.yaw_rate, r.command.jump_height);
    tick["contacts"] = std::vector<bool>(r.contacts.begin(), r.contacts.end());
    tick["reset_triggered"] = r.reset_triggered;
    return tick;
  }

  ScenarioRunSpec spec_;
  int index_;
  struct Trial {  // the trial as it runs: its drawn scenario, its episode and the player of its requests
    Scenario script;
    std::unique_ptr<Episode> episode;
    std::unique_ptr<ScenarioPlayer> player;
  } trial_;
};

// A Python estimator: `make()` gives an object per episode with update(o, imu) -> 4 numbers
// (h, vx, vy, vz) and, optionally, reset(). o is a (47,) array; imu a dict of the IMU extension.
class PyEstimator : public Estimator {
 public:
  PyEstimator(py::object object, std::string name) : object_(std::move(object)), name_(std::move(name)) {}
  ~PyEstimator() override {
    py::gil_scoped_acquire gil;
    object_ = py::object();
  }
  void reset() override {
    py::gil_scoped_acquire gil;
    if (py::hasattr(object_, "reset")) object_.attr("reset")();
  }
  Privileged update(const Observation& o, const ImuExtension& imu) override {
    py::gil_scoped_acquire gil;
    py::dict ext;
    py::array_t<double> gyro({imu.count, 3}), accel({imu.count, 3});
    for (int i = 0; i < imu.count; ++i)
      for (int a = 0; a < 3; ++a) gyro.mutable_at(i, a) = imu.gyro[i][a], accel.mutable_at(i, a) = imu.accel[i][a];
    ext["gyro"] = gyro;
    ext["accel"] = accel;
    ext["dt"] = imu.dt;
    ext["stance_phase"] = array_of(imu.stance_phase.data(), imu.stance_phase.size());
    const py::object out = object_.attr("update")(array_of(o.values.data(), o.values.size()), ext);
    const auto v = out.cast<std::vector<double>>();
    if (v.size() != kPrivDim)
      throw std::runtime_error("estimator '" + name_ + "': update returned " + std::to_string(v.size()) +
                               " values, expected 4 (h, vx, vy, vz)");
    return {v[0], v[1], v[2], v[3]};
  }
  std::string_view name() const override { return name_; }

 private:
  py::object object_;
  std::string name_;
};

// The Python objects the registry's kinds hold: let go of at interpreter exit (atexit), while the
// GIL can still be had, rather than by the registry's static destructor after Python is gone.
std::vector<std::shared_ptr<py::object>>& python_held() {
  static std::vector<std::shared_ptr<py::object>> held;
  return held;
}

void register_estimator(const std::string& name, py::object make, const std::string& summary) {
  EstimatorKind kind;
  kind.name = name;
  kind.summary = summary.empty() ? "a Python estimator" : summary;
  kind.made = EstimatorKind::Made::FromConfig;
  auto shared = std::make_shared<py::object>(std::move(make));
  python_held().push_back(shared);
  kind.make = [shared, name](const EstimatorSource& s) -> std::unique_ptr<Estimator> {
    py::gil_scoped_acquire gil;
    return std::make_unique<PyEstimator>((*shared)(), s.name.empty() ? name : s.name);
  };
  register_estimator_kind(kind);
}

// The arrays of a dataset folder, memory-mapped by numpy, and its meta.json; checked first.
py::dict load_dataset(const std::string& dir) {
  const fs::path folder = dir;
  py::module_ np = py::module_::import("numpy");
  py::dict out;
  for (const char* name : {"obs", "priv", "episode_start"}) {
    const fs::path file = folder / (std::string(name) + ".npy");
    if (!fs::is_regular_file(file))
      throw std::runtime_error(file.string() + ": not found (a dataset has obs.npy, priv.npy and episode_start.npy)");
    out[name] = np.attr("load")(file.string(), py::arg("mmap_mode") = "r");
  }
  for (const auto& entry : fs::directory_iterator(folder))
    if (entry.path().extension() == ".npy" && !out.contains(entry.path().stem().string()))
      out[py::str(entry.path().stem().string())] = np.attr("load")(entry.path().string(), py::arg("mmap_mode") = "r");
  const auto rows = [&](const char* name) { return out[name].attr("shape").cast<py::tuple>()[0].cast<int64_t>(); };
  const auto cols = [&](const char* name) { return out[name].attr("shape").cast<py::tuple>()[1].cast<int64_t>(); };
  if (cols("obs") != kObsDim || cols("priv") != kPrivDim || rows("obs") != rows("priv"))
    throw std::runtime_error(dir + ": obs.npy must be N x 47 and priv.npy N x 4 with the same N");
  const fs::path meta = folder / "meta.json";
  out["meta"] = fs::is_regular_file(meta)
                    ? py::module_::import("json").attr("loads")(
                          py::module_::import("pathlib").attr("Path")(meta.string()).attr("read_text")())
                    : py::object(py::dict());
  return out;
}

// eval --scenario's trials with each driver; the results as results.json has them. trace: also
// each run's per-tick truth and estimates of trial `trace_trial`.
py::object run_scenario(const std::string& scenario, const std::vector<std::string>& estimators,
                        std::vector<std::string> drivers, int trials, uint64_t seed, const std::string& condition,
                        const std::string& policy, int threads, bool trace, int trace_trial) {
  if (trials < 1) throw std::invalid_argument("trials: at least 1");
  if (drivers.empty()) drivers = estimators;
  nlohmann::json results;
  py::dict traces;
  std::vector<Trace> kept;
  {
    py::gil_scoped_release release;
    ScenarioRunSpec spec = make_spec(scenario, estimators, drivers.front(), seed, condition, policy);
    spec.trials = trials;
    for (const auto& driver : drivers)
      if (std::find(estimators.begin(), estimators.end(), driver) == estimators.end())
        throw std::invalid_argument("driver: '" + driver + "' is not among the estimators");
    std::vector<TrialLog> logs;
    for (const auto& driver : drivers) {
      spec.driver = driver;
      auto run = run_scenario_trials(spec, threads);
      logs.insert(logs.end(), run.begin(), run.end());
      if (trace) {
        kept.emplace_back();
        run_scenario_trial(spec, trial_scenarios(spec).at(trace_trial), trace_trial, &kept.back());
      }
    }
    const auto runs = scenario_runs(logs, drivers, spec.task, seed, trials);
    results = scenario_results(spec.source, seed, trials, estimators, runs, default_root());
  }
  py::object out = json_to_python(results);
  if (trace) {
    for (size_t d = 0; d < drivers.size(); ++d) {
      const Trace& t = kept[d];
      py::dict one;
      one["time"] = array_of(t.time.data(), t.time.size());
      py::array_t<double> truth({static_cast<py::ssize_t>(t.truth.size()), py::ssize_t{4}});
      for (size_t i = 0; i < t.truth.size(); ++i)
        for (int k = 0; k < 4; ++k) truth.mutable_at(i, k) = t.truth[i][k];
      one["truth"] = truth;
      py::dict estimates;
      for (size_t e = 0; e < t.names.size(); ++e) {
        py::array_t<double> values({static_cast<py::ssize_t>(t.estimates.size()), py::ssize_t{4}});
        for (size_t i = 0; i < t.estimates.size(); ++i)
          for (int k = 0; k < 4; ++k) values.mutable_at(i, k) = t.estimates[i][e][k];
        estimates[py::str(t.names[e])] = values;
      }
      one["estimates"] = estimates;
      traces[py::str(drivers[d])] = one;
    }
    out["traces"] = traces;
  }
  return out;
}

}  // namespace set::python

PYBIND11_MODULE(set_inspector, m) {
  using namespace set::python;
  m.doc() = "SET Inspector from Python: episodes, estimators, datasets and evaluation (docs/python.md).";
  set::register_torch_estimator_kind();
  py::module_::import("atexit").attr("register")(py::cpp_function([] {
    for (auto& object : python_held()) *object = py::object();
  }));
  m.def(
      "set_root", [](const std::string& root) { set::set_default_root(root); },
      "Use assets/ and configs/ from this folder (default: the source tree the module was built from).");
  m.def(
      "estimator_kinds", [] { return set::estimator_kinds(); }, "Every estimator kind, in the registry's order.");
  m.def(
      "available_estimators", [] { return set::available_estimators(set::default_root()); },
      "Every estimator name that can be made now (kinds and the variants with weights).");
  py::class_<PyEpisode>(m, "Episode",
                        "One trial of a scenario, stepped one estimator tick (50 Hz) at a time, as eval --scenario "
                        "runs trial `index` for `seed`.")
      .def(py::init<const std::string&, std::vector<std::string>, const std::string&, uint64_t, int, const std::string&,
                    const std::string&>(),
           py::arg("scenario") = "walk", py::arg("estimators") = std::vector<std::string>{"truth"},
           py::arg("driver") = "", py::arg("seed") = 1, py::arg("index") = 0, py::arg("condition") = "nominal",
           py::arg("policy") = "model")
      .def("reset", &PyEpisode::reset, py::arg("seed") = py::none(), py::arg("index") = py::none(),
           "Starts the trial (again): returns (None, info).")
      .def("step", &PyEpisode::step,
           "One estimator tick: (tick, reward, terminated, truncated, info); tick holds o, truth, every estimate.")
      .def(
          "command",
          [](PyEpisode& e, double vx, double vy, double yaw_rate) {
            py::dict d;
            d["type"] = "command", d["vx"] = vx, d["vy"] = vy, d["yaw_rate"] = yaw_rate;
            return e.request(d);
          },
          py::arg("vx") = 0.0, py::arg("vy") = 0.0, py::arg("yaw_rate") = 0.0, "Sets the command now.")
      .def(
          "skill",
          [](PyEpisode& e, const std::string& skill, std::optional<double> height) {
            py::dict d;
            d["type"] = "jump", d["skill"] = skill;
            if (height) d["height"] = *height;
            return e.request(d);
          },
          py::arg("skill") = "jump", py::arg("height") = py::none(), "Asks for a skill now.")
      .def(
          "push",
          [](PyEpisode& e, double dv, py::object direction, double duration) {
            py::dict d;
            d["type"] = "push", d["dv"] = dv, d["direction"] = direction, d["duration"] = duration;
            return e.request(d);
          },
          py::arg("dv") = 0.5, py::arg("direction") = "left", py::arg("duration") = 0.1, "Pushes the robot now.")
      .def("request", &PyEpisode::request, "Applies one scenario event (a dict as in a scenario file) now.")
      .def("truth", &PyEpisode::truth, "The true o' (h, vx, vy, vz) now.")
      .def("time", &PyEpisode::time, "Scenario time, s.");
  m.def("register_estimator", &register_estimator, py::arg("name"), py::arg("make"), py::arg("summary") = "",
        "Registers a Python estimator kind: make() returns an object with update(o, imu) -> (h, vx, vy, vz) and "
        "optionally reset().");
  m.def("load_dataset", &load_dataset, py::arg("dir"), "A collect dataset's arrays, memory-mapped, and its meta.");
  m.def("run_scenario", &run_scenario, py::arg("scenario") = "walk",
        py::arg("estimators") = std::vector<std::string>{"truth"}, py::arg("drivers") = std::vector<std::string>{},
        py::arg("trials") = 1, py::arg("seed") = 1, py::arg("condition") = "nominal", py::arg("policy") = "model",
        py::arg("threads") = 1, py::arg("trace") = false, py::arg("trace_trial") = 0,
        "eval --scenario's trials; the results as results.json has them (and traces with trace=True).");
}
