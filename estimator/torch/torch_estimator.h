#pragma once
// An estimator written in PyTorch, run every tick through LibTorch: a TorchScript module and its
// contract (torch_contract.h). The loader checks the contract against the module with sample inputs
// and refuses a mismatch with a message naming the field (inputs, feedback, outputs). Inference
// runs on one thread, under c10::InferenceMode, on window buffers made once at load.
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "estimator/estimator.h"
#include "estimator/torch/torch_contract.h"

namespace set {

struct TorchModelError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class TorchEstimator : public Estimator, public TeacherForcing {
 public:
  // Loads the module and the contract beside it (torch_contract_path). Throws TorchModelError
  // (or ConfigError for the contract file) naming the file and the field.
  static std::unique_ptr<TorchEstimator> load(const std::filesystem::path& module, std::string name);
  ~TorchEstimator() override;

  void reset() override;
  Privileged update(const Observation& o, const ImuExtension& imu) override;
  std::string_view name() const override { return name_; }
  // With feedback: this tick's fed-back output replaced by the truth (in the module's raw units).
  void replace_last_feedback(const Privileged& truth) override;
  TeacherForcing* teacher_forcing() override { return contract_.feedback ? this : nullptr; }
  const TorchContract& contract() const { return contract_; }

  struct Module;  // the LibTorch side, defined in torch_estimator.cpp only

 private:
  TorchEstimator(std::unique_ptr<Module> module, TorchContract contract, std::string name);
  std::unique_ptr<Module> module_;
  TorchContract contract_;
  std::string name_;
  int steps_ = 0;  // ticks in the window, up to contract_.context
};

// Registers the `torch` kind (torch:MODULE.pt) in the estimator registry. Called once by the
// programs that offer it (set-inspector's main, the tests); a second call does nothing.
void register_torch_estimator_kind();

}  // namespace set
