#pragma once
// The matrix types of the training passes: row-major, one row per token (or per sample).
#include <Eigen/Dense>

namespace set {

template <typename T>
using RowMat = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
template <typename T>
using Vec = Eigen::Matrix<T, Eigen::Dynamic, 1>;
template <typename T>
using ConstWeight = Eigen::Map<const RowMat<T>>;  // a Linear weight (out, in) in the flat buffer

}  // namespace set
