#include "estimator/torch/torch_estimator.h"

#include <ATen/Parallel.h>
#include <torch/script.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

#include "estimator/registry/registry.h"

namespace set {

namespace fs = std::filesystem;

// The module, the window's tensors (made once) and the argument list forward() reads.
struct TorchEstimator::Module {
  torch::jit::script::Module module;
  torch::Tensor x, y;  // (1, context, inputs) and, with feedback, (1, context, 4)
};

namespace {

std::string first_line(const std::string& text) { return text.substr(0, text.find('\n')); }

std::string shape_text(const torch::Tensor& t) {
  std::ostringstream s;
  s << t.sizes();
  return s.str();
}

// forward on the first `steps` rows of the window (the whole window when it is full): the module's
// output as it returns it.
torch::Tensor forward(TorchEstimator::Module& m, int steps, bool feedback) {
  const bool full = steps == m.x.size(1);
  std::vector<torch::jit::IValue> args;
  args.emplace_back(full ? m.x : m.x.narrow(1, 0, steps));
  if (feedback) args.emplace_back(full ? m.y : m.y.narrow(1, 0, steps));
  return m.module.forward(std::move(args)).toTensor();
}

// This tick's row of an output of shape (1, 4) or (1, T, 4), as a (4) tensor.
torch::Tensor last_row(const torch::Tensor& out) {
  return out.dim() == 3 ? out.select(1, out.size(1) - 1).reshape({-1}) : out.reshape({-1});
}

void check_against_module(TorchEstimator::Module& m, const TorchContract& c, const fs::path& file) {
  const std::string where = file.string() + ": ";
  const size_t arguments = m.module.get_method("forward").function().getSchema().arguments().size() - 1;
  if (arguments != (c.feedback ? 2u : 1u))
    throw TorchModelError(where + "feedback: the contract says " + (c.feedback ? "true" : "false") +
                          ", so forward must take " + (c.feedback ? "2 inputs (x, y)" : "1 input (x)") +
                          ", but it takes " + std::to_string(arguments));
  for (int steps : {1, c.context}) {
    torch::Tensor out;
    try {
      out = forward(m, steps, c.feedback);
    } catch (const std::exception& e) {
      throw TorchModelError(where + "inputs: the module refused x of shape (1, " + std::to_string(steps) + ", " +
                            std::to_string(c.inputs.size()) + ")" + (c.feedback ? " with y (1, T, 4)" : "") +
                            " (the contract lists " + std::to_string(c.inputs.size()) +
                            " inputs): " + first_line(e.what()));
    }
    const bool shape_ok = (out.dim() == 2 && out.size(0) == 1 && out.size(1) == kPrivDim) ||
                          (out.dim() == 3 && out.size(0) == 1 && out.size(1) == steps && out.size(2) == kPrivDim);
    if (!shape_ok)
      throw TorchModelError(where + "outputs: the module returned shape " + shape_text(out) +
                            " for T = " + std::to_string(steps) + ", expected (1, 4) or (1, T, 4)");
    if (out.scalar_type() != torch::kFloat32)
      throw TorchModelError(where + "outputs: the module returned " + std::string(c10::toString(out.scalar_type())) +
                            ", expected float32");
    if (!torch::isfinite(out).all().item<bool>())
      throw TorchModelError(where + "outputs: the module returned non-finite values on a sample input (x = 0)");
  }
}

}  // namespace

TorchEstimator::TorchEstimator(std::unique_ptr<Module> module, TorchContract contract, std::string name)
    : module_(std::move(module)), contract_(std::move(contract)), name_(std::move(name)) {}

TorchEstimator::~TorchEstimator() = default;

std::unique_ptr<TorchEstimator> TorchEstimator::load(const fs::path& file, std::string name) {
  TorchContract contract = read_torch_contract(torch_contract_path(file));
  at::set_num_threads(1);
  auto m = std::make_unique<Module>();
  try {
    m->module = torch::jit::load(file.string());
  } catch (const std::exception& e) {
    throw TorchModelError(file.string() + ": not a TorchScript module: " + first_line(e.what()));
  }
  m->module.eval();
  const auto options = torch::TensorOptions().dtype(torch::kFloat32);
  m->x = torch::zeros({1, contract.context, static_cast<int64_t>(contract.inputs.size())}, options);
  m->y = torch::zeros({1, contract.context, kPrivDim}, options);
  {
    c10::InferenceMode guard;
    check_against_module(*m, contract, file);
  }
  auto estimator =
      std::unique_ptr<TorchEstimator>(new TorchEstimator(std::move(m), std::move(contract), std::move(name)));
  estimator->reset();
  return estimator;
}

void TorchEstimator::reset() {
  module_->x.zero_();
  module_->y.zero_();
  steps_ = 0;
}

Privileged TorchEstimator::update(const Observation& o, const ImuExtension&) {
  const TorchContract& c = contract_;
  const int n = static_cast<int>(c.inputs.size());
  float* x = module_->x.data_ptr<float>();
  float* y = module_->y.data_ptr<float>();
  if (steps_ == c.context) {  // a full window slides by one tick
    std::memmove(x, x + n, sizeof(float) * n * (c.context - 1));
    std::memmove(y, y + kPrivDim, sizeof(float) * kPrivDim * (c.context - 1));
  } else {
    ++steps_;
  }
  float* row = x + n * (steps_ - 1);
  for (int i = 0; i < n; ++i) row[i] = static_cast<float>((o.values[c.inputs[i]] - c.input_mean[i]) / c.input_std[i]);
  float* fed = y + kPrivDim * (steps_ - 1);
  std::fill(fed, fed + kPrivDim, 0.0f);
  torch::Tensor out;
  {
    c10::InferenceMode guard;
    out = last_row(forward(*module_, steps_, c.feedback)).contiguous();
  }
  const float* raw = out.data_ptr<float>();
  std::array<double, kPrivDim> estimate{};
  for (int k = 0; k < kPrivDim; ++k) {
    estimate[c.outputs[k]] = static_cast<double>(raw[k]) * c.output_std[k] + c.output_mean[k];
    fed[k] = raw[k];  // what the next ticks read as this tick's output
  }
  return Privileged::from_array(estimate);
}

void TorchEstimator::replace_last_feedback(const Privileged& truth) {
  if (steps_ == 0) return;
  float* fed = module_->y.data_ptr<float>() + kPrivDim * (steps_ - 1);
  const auto t = truth.as_array();
  for (int k = 0; k < kPrivDim; ++k)
    fed[k] = static_cast<float>((t[contract_.outputs[k]] - contract_.output_mean[k]) / contract_.output_std[k]);
}

void register_torch_estimator_kind() {
  if (find_estimator_kind("torch")) return;
  EstimatorKind kind;
  kind.name = "torch";
  kind.summary = "a TorchScript module and its contract: torch:MODULE.pt (docs/python.md)";
  kind.made = EstimatorKind::Made::FromFile;
  kind.make = [](const EstimatorSource& s) -> std::unique_ptr<Estimator> {
    return TorchEstimator::load(s.file, s.name);
  };
  kind.shipped = [](const fs::path& root) {  // assets/weights/NAME.pt with its contract beside it
    std::vector<std::string> modules;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(root / "assets" / "weights", ec))
      if (entry.path().extension() == ".pt" && fs::is_regular_file(torch_contract_path(entry.path()), ec))
        modules.push_back(entry.path().filename().string());
    std::sort(modules.begin(), modules.end());
    return modules;
  };
  kind.feeds_back = true;  // when its contract says so: the object's teacher_forcing() tells
  register_estimator_kind(kind);
}

}  // namespace set
