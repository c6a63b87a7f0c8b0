#pragma once
// A learned estimator's tick in physical units, around its tick on normalized values.
#include <array>
#include <vector>

#include "estimator/dataset.h"
#include "estimator/types.h"

namespace set {

// o normalized into obs_in (kObsDim values), run(obs_in, out) on normalized values, and out
// (kPrivDim values) back in physical units as o'.
template <typename Run>
Privileged normalized_update(const Normalization& norm, const Observation& o, std::vector<float>& obs_in,
                             std::vector<float>& out, Run&& run) {
  for (int k = 0; k < kObsDim; ++k) obs_in[k] = norm.obs(k, o.values[k]);
  run(obs_in.data(), out.data());
  std::array<double, kPrivDim> a{};
  for (int k = 0; k < kPrivDim; ++k) a[k] = norm.priv_value(k, out[k]);
  return Privileged::from_array(a);
}

}  // namespace set
