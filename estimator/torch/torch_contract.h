#pragma once
// The contract of an estimator written in PyTorch and run here through LibTorch: a JSON file beside
// the TorchScript module (MODULE.pt -> MODULE.contract.json) that says what the module reads and
// writes. Read with ConfigReader: every key is checked, unknown keys are errors naming the key.
//
//   {
//     "format": "set-inspector torch contract 1",
//     "inputs": ["omega_x", ..., "cmd_jump"],     o's values by name (estimator/observation_names.h), in
//                                                 the order of the module's input columns
//     "input_mean": [...], "input_std": [...],    optional, one per input: the module reads (o - mean) / std
//     "context": 20,                              ticks in the window (1: this tick only)
//     "feedback": false,                          true: the module also reads its own past outputs
//     "outputs": ["h", "vx", "vy", "vz"],         the module's output columns, each of o' once
//     "output_mean": [...], "output_std": [...],  optional, one per output: o' = raw * std + mean
//     "units": {"h": "m", "vx": "m/s", "vy": "m/s", "vz": "m/s"},
//     "frame": "trunk"                            v in the trunk frame, h the trunk CoM's world z
//   }
//
// The module's forward: forward(x) or, with feedback, forward(x, y), where x is (1, T, inputs) and
// y is (1, T, 4) holding the module's raw outputs of the window's earlier ticks in their rows (the
// last row, this tick's, is zeros); T grows from 1 to context as the episode starts. It returns
// (1, 4) or (1, T, 4) (the last row is this tick's), raw: o' after the output normalization.
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "estimator/types.h"

namespace set {

inline constexpr const char* kTorchContractFormat = "set-inspector torch contract 1";

struct TorchContract {
  std::vector<int> inputs;                   // indices into o, in the module's column order
  std::vector<float> input_mean, input_std;  // one per input (0 and 1 when the file gives none)
  int context = 1;
  bool feedback = false;
  std::array<int, kPrivDim> outputs{0, 1, 2, 3};                      // the o' index of each output column
  std::array<float, kPrivDim> output_mean{}, output_std{1, 1, 1, 1};  // per output column
};

// The contract file beside a module: MODULE.pt -> MODULE.contract.json.
std::filesystem::path torch_contract_path(std::filesystem::path module);
// Throws ConfigError naming the file and the field at fault.
TorchContract read_torch_contract(const std::filesystem::path& file);

}  // namespace set
