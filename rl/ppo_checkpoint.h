#pragma once
// A PPO run's checkpoint: everything needed to resume it bit-identically at an iteration boundary.
// One safetensors file (Python reads it as it is):
//   tensors   the model's ("actor.layers.<i>.weight", ..., "actor.log_std", "critic.layers.<i>.*"),
//             "optimizer.exp_avg" and "optimizer.exp_avg_sq" (AdamW's moments, one per parameter),
//             "envs.observation" (N, obs_dim): the raw observation each env is in
//   metadata  "format" = "set-inspector-ppo-checkpoint", "config" = the trainer config (JSON), and
//             "state" (JSON): iteration, env steps, learning rate, AdamW's step count, the
//             observation normalizer, every Rng state (minibatch shuffles, each env's actions),
//             each env's episode counter, running return and length, the recent-episode window,
//             and each env's own state from Environment::save_state().
// Envs are resumed through that hook (not by resetting them), so episodes run on across a resume
// as they would have without one. Doubles in the JSON round-trip exactly (nlohmann-json writes the
// shortest text that reads back to the same bits); NaN and infinities cannot be stored.
#include <filesystem>

#include "rl/ppo_trainer.h"

namespace set {

// Throws FormatError naming the file on an I/O failure, and std::logic_error when an env cannot
// save its state.
void save_ppo_checkpoint(const PpoTrainer& trainer, const std::filesystem::path& file);
// Loads into a trainer built with the same config (the thread count may differ) and the same kind
// of envs. Throws FormatError naming the file for a missing, truncated or foreign file, a config
// that differs, a tensor of the wrong shape, a missing or malformed state entry, or an env that
// refuses its state. The trainer is left unchanged unless an env refuses its state (then the envs
// before it hold the loaded state: build a fresh trainer).
void load_ppo_checkpoint(PpoTrainer& trainer, const std::filesystem::path& file);

// A warm start: a fresh trainer takes another run's model (actor, its log-std, critic) and
// observation normalizer from that run's checkpoint; its optimizer, envs, counters and Rngs stay
// fresh (its own config and seed). The network sizes (obs_dim, act_dim, hidden layers) must match,
// everything else may differ. Returns the checkpoint's iteration. Throws FormatError naming the
// file for a missing or foreign file, other network sizes, a missing tensor or a non-finite
// weight; the trainer is unchanged then.
int warm_start_from_ppo_checkpoint(PpoTrainer& trainer, const std::filesystem::path& file);

}  // namespace set
