#pragma once
// Normalization statistics for a test model: every observation shifted by obs_mean and scaled by
// obs_std, o' by the given mean and spread per target (h, vx, vy, vz).
#include <array>

#include "estimator/dataset.h"
#include "estimator/types.h"

namespace set::test {

inline Normalization test_normalization(float obs_mean, float obs_std, const std::array<float, kPrivDim>& priv_mean,
                                        const std::array<float, kPrivDim>& priv_std) {
  Normalization n;
  n.obs_mean.assign(kObsDim, obs_mean);
  n.obs_std.assign(kObsDim, obs_std);
  n.priv_mean.assign(priv_mean.begin(), priv_mean.end());
  n.priv_std.assign(priv_std.begin(), priv_std.end());
  return n;
}

// Observations and o' as they are.
inline Normalization identity_normalization() { return test_normalization(0, 1, {0, 0, 0, 0}, {1, 1, 1, 1}); }

// Observations as they are; o' around a standing trunk (h 0.25 m).
inline Normalization unit_normalization() { return test_normalization(0, 1, {0.25f, 0, 0, 0}, {0.01f, 0.5f, 0.5f, 0.5f}); }

}  // namespace set::test
