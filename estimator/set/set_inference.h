#pragma once
// SET in the control loop: one update per estimator tick, feeding back its OWN past outputs as
// the o' tokens (never the truth), on preallocated buffers (llama2.c's RunState): nothing is
// allocated per tick.
//
// Window at tick t with n = min(t, H) steps: tokens (o_{t-n+1}, ô'_{t-n+1}, ..., o_t), 2n - 1 rows;
// ô'_t is read at the o_t token (the causal mask makes a trailing ô'_t token irrelevant). Before H
// ticks exist the window is simply shorter. The step embedding is indexed by the position in the
// window (0 = oldest), as in training. A model without feedback (SetConfig::feedback false) reads
// the window (o_{t-n+1}, ..., o_t), n rows, and its outputs are fed nowhere.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "estimator/estimator.h"
#include "estimator/set/set_model.h"

namespace set {

class SetEstimator : public Estimator, public TeacherForcing {
 public:
  explicit SetEstimator(const SetModelFile& model, std::string name = "set");
  // Throws FormatError naming the file (bad file, wrong dims for o or o').
  static std::unique_ptr<SetEstimator> load(const std::filesystem::path& file, std::string name = "set");

  void reset() override;
  Privileged update(const Observation& o, const ImuExtension& imu) override;
  std::string_view name() const override { return name_; }

  // Teacher-forced scoring: replace the o' token of the latest step (its own output) by the truth.
  void replace_last_feedback(const Privileged& truth) override;
  // Only a model that feeds back its outputs can be teacher-forced.
  TeacherForcing* teacher_forcing() override { return config_.feedback ? this : nullptr; }
  // The same tick on normalized values: obs (obs_dim) in, o' (priv_dim) out. Used by update().
  void update_normalized(const float* obs, float* priv_out);

  const SetConfig& config() const { return config_; }
  int window_steps() const { return steps_; }
  // Sum of the capacities of all working buffers, in floats (constant after construction).
  size_t buffer_capacity() const;
  // The last o_t query's attention, filled by every update() (no second pass, no allocation).
  const AttentionSnapshot* attention() const override { return &attention_; }

 private:
  struct LinearT {  // a Linear layer's weight, transposed to (in, out), and its bias
    const float* wt;
    const float* b;
  };
  struct BlockT {
    const float *ln1_g, *ln1_b, *ln2_g, *ln2_b;
    LinearT qkv, proj, fc, mproj;
  };
  LinearT transposed(size_t w_offset, size_t b_offset, int out, int in);
  // The forward pass of one tick, in the pieces of the training pass (set_forward.cpp).
  void gather_window(int n);
  int window_tokens(int n) const { return config_.feedback ? 2 * n - 1 : n; }
  void embedding(int n);
  void block(int l, int tokens);
  // Causal attention of rows first..T-1; keep (heads, 2H), when given, receives row T-1's weights.
  void attention(int first, int T, float* keep);
  void head(int steps, float* priv_out);

  SetConfig config_;
  Normalization norm_;
  std::string name_;
  std::vector<float> params_;  // as trained, PyTorch layout
  std::vector<float> wt_;      // transposed Linear weights
  LinearT embed_obs_{}, embed_priv_{}, head_{};
  std::vector<BlockT> blocks_;
  const float *step_ = nullptr, *eln_g_ = nullptr, *eln_b_ = nullptr, *lnf_g_ = nullptr, *lnf_b_ = nullptr;

  // Ring of the last H steps: normalized o and the normalized ô' it produced.
  std::vector<float> obs_ring_, priv_ring_;
  int newest_ = -1, steps_ = 0;
  // Working buffers, sized for 2H tokens.
  std::vector<float> obs_win_, priv_win_, eo_, ep_, x_, a_, qkv_, y_, tmp_, hidden_, scores_, keys_t_, out_, obs_in_;
  AttentionSnapshot attention_;
};

}  // namespace set
