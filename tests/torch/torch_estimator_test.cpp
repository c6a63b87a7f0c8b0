// The torch estimator kind: TorchScript modules written by tests/torch/make_modules.py (Debian's
// python3-torch) run through LibTorch as the contract beside each says; every broken field of a
// contract is refused with a message naming it.
#include "estimator/torch/torch_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "common/config_reader.h"
#include "common/paths.h"
#include "common/provenance.h"
#include "engine/robot/estimator_factory.h"
#include "tests/common/temp_dir.h"

namespace set {
namespace {

namespace fs = std::filesystem;

// The modules, written once per version of make_modules.py and shared by the test processes (ctest
// runs each test in its own): a folder named by the script's hash, made under another name and
// renamed into place, so that a process never sees half of it.
fs::path modules() {
  static const fs::path dir = [] {
    const fs::path script = project_root() / "tests/torch/make_modules.py";
    const fs::path done = fs::temp_directory_path() / ("set-torch-modules-" + fnv1a_hex(hash_file(script)));
    if (fs::exists(done / "echo.pt")) return done;
    const test::TempDir scratch;
    const fs::path making = scratch.path / "modules";
    const std::string run = "/usr/bin/python3 " + script.string() + " " + making.string();
    EXPECT_EQ(std::system(run.c_str()), 0) << run << " (needs Debian's python3-torch)";
    std::error_code ec;
    fs::rename(making, done, ec);  // fails when another process was first: its folder is as good
    return done;
  }();
  return dir;
}

Observation observation(double omega_x, double omega_y, double omega_z, double gravity_z) {
  Observation o;
  o.values[Observation::kOmega + 0] = omega_x;
  o.values[Observation::kOmega + 1] = omega_y;
  o.values[Observation::kOmega + 2] = omega_z;
  o.values[Observation::kGravity + 2] = gravity_z;
  return o;
}

// The load's error message, or "" when it loads.
std::string load_error(const std::string& module) {
  try {
    TorchEstimator::load(modules() / (module + ".pt"), "torch");
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(TorchEstimator, RunsTheModuleOnTheContractsInputsInOrder) {
  auto e = TorchEstimator::load(modules() / "echo.pt", "torch:echo.pt");
  EXPECT_EQ(e->name(), "torch:echo.pt");
  EXPECT_EQ(e->teacher_forcing(), nullptr);  // no feedback
  const Privileged p = e->update(observation(0.5, -0.25, 2.0, -1.0), {});
  EXPECT_FLOAT_EQ(p.h, 0.5);
  EXPECT_FLOAT_EQ(p.vx, -0.25);
  EXPECT_FLOAT_EQ(p.vy, 2.0);
  EXPECT_FLOAT_EQ(p.vz, -1.0);
}

TEST(TorchEstimator, NormalizesInputsAndOutputsAndReordersTheOutputs) {
  // outputs ["vx", "h", "vy", "vz"]; input (o - [1,2,3,4]) / 2; o' = raw * [10,1,1,1] + [0.5,0,0,0].
  auto e = TorchEstimator::load(modules() / "echo_normalized.pt", "torch");
  const Privileged p = e->update(observation(3, 4, 5, 6), {});
  EXPECT_FLOAT_EQ(p.vx, 1 * 10 + 0.5);
  EXPECT_FLOAT_EQ(p.h, 1);
  EXPECT_FLOAT_EQ(p.vy, 1);
  EXPECT_FLOAT_EQ(p.vz, 1);
}

TEST(TorchEstimator, TheWindowGrowsToTheContextThenSlides) {
  auto e = TorchEstimator::load(modules() / "window_sum.pt", "torch");
  const double expected[] = {1, 3, 6, 9, 12};  // context 3: 1, 1+2, 1+2+3, 2+3+4, 3+4+5
  for (int t = 0; t < 5; ++t) EXPECT_FLOAT_EQ(e->update(observation(t + 1, 0, 0, 0), {}).h, expected[t]) << t;
  e->reset();
  EXPECT_FLOAT_EQ(e->update(observation(7, 0, 0, 0), {}).h, 7);  // a new episode's window
}

TEST(TorchEstimator, FeedsBackItsOwnOutputsAndTheTruthWhenTeacherForced) {
  auto e = TorchEstimator::load(modules() / "feedback.pt", "torch");
  ASSERT_NE(e->teacher_forcing(), nullptr);
  // out = 1 + the sum of the outputs fed back over the window (context 3).
  const double expected[] = {1, 2, 4, 7, 12};  // 1; 1+1; 1+1+2; 1+2+4 (slid); 1+4+7
  for (int t = 0; t < 5; ++t) EXPECT_FLOAT_EQ(e->update({}, {}).h, expected[t]) << t;
  e->teacher_forcing()->replace_last_feedback({100, 0, 0, 0});
  EXPECT_FLOAT_EQ(e->update({}, {}).h, 1 + 7 + 100);
}

TEST(TorchEstimator, ABrokenContractIsRefusedNamingTheField) {
  const std::pair<const char*, const char*> cases[] = {  // module, what its error says
      {"wrong_width", "inputs: the module refused x of shape (1, 1, 4)"},
      {"three_outputs", "outputs: the module returned shape [1, 3]"},
      {"not_finite", "outputs: the module returned non-finite values"},
      {"feedback_arity", "feedback: the contract says true"},
      {"unknown_input", "key \"inputs\": element 3 \"gravity_w\" is not one of"},
      {"missing_output", "key \"outputs\": expected each of h, vx, vy, vz once"},
      {"wrong_unit", "units.h"},
      {"unknown_key", "colour"},
      {"no_contract", "no_contract.contract.json"},
      {"not_a_module", "not a TorchScript module"},
  };
  for (const auto& [module, expected] : cases) {
    const std::string error = load_error(module);
    EXPECT_NE(error.find(expected), std::string::npos) << module << ": " << error;
  }
}

TEST(TorchEstimator, TheFactoryMakesTorchNamesAndRefusesBadOnes) {
  register_torch_estimator_kind();
  register_torch_estimator_kind();  // a second call does nothing
  const std::string name = "torch:" + (modules() / "echo.pt").string();
  MadeEstimator made = make_estimator(name, project_root());
  EXPECT_EQ(made.name, name);
  EXPECT_EQ(made.file, modules() / "echo.pt");
  EXPECT_FLOAT_EQ(made.estimator->update(observation(0.125, 0, 0, 0), {}).h, 0.125);
  EXPECT_THROW(parse_estimator_name("torch"), EstimatorError);   // no file
  EXPECT_THROW(parse_estimator_name("torch:"), EstimatorError);  // no file
  try {
    make_estimator("torch:" + (modules() / "three_outputs.pt").string(), project_root());
    ADD_FAILURE() << "made";
  } catch (const EstimatorError& e) {
    EXPECT_NE(std::string(e.what()).find("outputs:"), std::string::npos) << e.what();
  }
  EXPECT_THROW(make_estimator("torch:no-such-module.pt", project_root()), EstimatorError);
}

}  // namespace
}  // namespace set
