#include "estimator/set/set_unroll.h"

#include "common/random.h"

namespace set {

namespace {

// Pass k's batch: the given one for pass 0, else the previous pass's predictions as the o' tokens.
template <typename T>
SetBatch<T> pass_batch(const SetBatch<T>& batch, const SetUnrollCache<T>& cache, int pass) {
  SetBatch<T> b = batch;
  if (pass > 0) b.priv = cache.fed[pass - 1].data();
  if (pass + 1 < static_cast<int>(cache.passes.size())) b.target = nullptr;
  return b;
}

}  // namespace

uint64_t unroll_pass_seed(uint64_t dropout_seed, int pass, int passes) {
  return pass == passes ? dropout_seed : derive_seed("unroll-pass", dropout_seed, static_cast<uint64_t>(pass));
}

template <typename T>
T set_unrolled_forward(const SetConfig& c, const SetLayout& L, const T* P, const SetBatch<T>& batch, int steps,
                       double dropout_p, uint64_t dropout_seed, SetUnrollCache<T>& cache) {
  cache.passes.resize(steps + 1);
  cache.fed.resize(steps);
  T sse(0);
  for (int k = 0; k <= steps; ++k) {
    sse = set_forward(c, L, P, pass_batch(batch, cache, k), dropout_p, unroll_pass_seed(dropout_seed, k, steps),
                      cache.passes[k]);
    if (k < steps) {
      const RowMat<T>& pred = cache.passes[k].pred;  // (B n, priv_dim), the layout of the o' tokens
      cache.fed[k].assign(pred.data(), pred.data() + pred.size());
    }
  }
  return sse;
}

template <typename T>
void set_unrolled_backward(const SetConfig& c, const SetLayout& L, const T* P, const SetBatch<T>& batch,
                           const SetUnrollCache<T>& cache, bool through_feedback, T loss_scale, T* G) {
  const int steps = static_cast<int>(cache.passes.size()) - 1;
  const SetBatch<T> last = pass_batch(batch, cache, steps);
  if (!through_feedback) {
    set_backward(c, L, P, last, cache.passes[steps], loss_scale, G);
    return;
  }
  Eigen::Map<const RowMat<T>> target(batch.target, batch.sequences * batch.steps, c.priv_dim);
  RowMat<T> dpred = T(2) * loss_scale * (cache.passes[steps].pred - target), d_priv;
  for (int k = steps; k >= 0; --k) {
    set_backward_from_predictions(c, L, P, pass_batch(batch, cache, k), cache.passes[k], dpred, G,
                                  k > 0 ? &d_priv : nullptr);
    if (k > 0) dpred.swap(d_priv);  // pass k's o' tokens are pass k-1's predictions
  }
}

template float set_unrolled_forward<float>(const SetConfig&, const SetLayout&, const float*, const SetBatch<float>&,
                                           int, double, uint64_t, SetUnrollCache<float>&);
template double set_unrolled_forward<double>(const SetConfig&, const SetLayout&, const double*,
                                             const SetBatch<double>&, int, double, uint64_t, SetUnrollCache<double>&);
template void set_unrolled_backward<float>(const SetConfig&, const SetLayout&, const float*, const SetBatch<float>&,
                                           const SetUnrollCache<float>&, bool, float, float*);
template void set_unrolled_backward<double>(const SetConfig&, const SetLayout&, const double*,
                                            const SetBatch<double>&, const SetUnrollCache<double>&, bool, double,
                                            double*);

}  // namespace set
