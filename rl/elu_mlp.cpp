#include "rl/elu_mlp.h"

#include <cmath>

#include "estimator/nn/linear.h"

namespace set {

EluMlp add_elu_mlp(ParamList& list, const std::string& prefix, int in, const std::vector<int>& hidden, int out) {
  EluMlp net;
  net.sizes.push_back(in);
  net.sizes.insert(net.sizes.end(), hidden.begin(), hidden.end());
  net.sizes.push_back(out);
  for (size_t i = 0; i + 1 < net.sizes.size(); ++i) {
    const std::string n = prefix + ".layers." + std::to_string(i) + ".";
    net.w.push_back(list.add(n + "weight", {net.sizes[i + 1], net.sizes[i]}, true));
    net.b.push_back(list.add(n + "bias", {net.sizes[i + 1]}, false));
  }
  return net;
}

template <typename T>
void elu_mlp_forward(const EluMlp& net, const T* P, int B, const T* x, EluMlpCache<T>& cache) {
  const int hidden = net.linears() - 1;
  cache.pre.resize(hidden);
  cache.act.resize(hidden);
  Eigen::Map<const RowMat<T>> input(x, B, net.in());
  for (int i = 0; i < hidden; ++i) {
    if (i == 0)
      linear_forward(input, P + net.w[0], P + net.b[0], net.sizes[1], cache.pre[0]);
    else
      linear_forward(cache.act[i - 1], P + net.w[i], P + net.b[i], net.sizes[i + 1], cache.pre[i]);
    cache.act[i].resize(B, net.sizes[i + 1]);
    // ELU (alpha 1): x for x > 0, exp(x) - 1 otherwise.
    cache.act[i].array() =
        (cache.pre[i].array() > T(0)).select(cache.pre[i].array(), cache.pre[i].array().exp() - T(1));
  }
  if (hidden == 0)
    linear_forward(input, P + net.w[0], P + net.b[0], net.out(), cache.out);
  else
    linear_forward(cache.act.back(), P + net.w[hidden], P + net.b[hidden], net.out(), cache.out);
}

template <typename T>
void elu_mlp_backward(const EluMlp& net, const T* P, int B, const T* x, EluMlpCache<T>& cache, T* G) {
  const int hidden = net.linears() - 1;
  Eigen::Map<const RowMat<T>> input(x, B, net.in());
  RowMat<T>& dy = cache.d_out;
  RowMat<T>& dx = cache.d_in;
  for (int i = hidden; i >= 0; --i) {
    if (i == 0) {
      linear_backward<T>(dy, input, P + net.w[0], G + net.w[0], G + net.b[0], nullptr);
      break;
    }
    linear_backward(dy, cache.act[i - 1], P + net.w[i], G + net.w[i], G + net.b[i], &dx);
    // ELU': 1 for x > 0, exp(x) = ELU(x) + 1 otherwise.
    dx.array() *= (cache.pre[i - 1].array() > T(0)).select(T(1), cache.act[i - 1].array() + T(1));
    dy.swap(dx);
  }
}

template void elu_mlp_forward<float>(const EluMlp&, const float*, int, const float*, EluMlpCache<float>&);
template void elu_mlp_forward<double>(const EluMlp&, const double*, int, const double*, EluMlpCache<double>&);
template void elu_mlp_backward<float>(const EluMlp&, const float*, int, const float*, EluMlpCache<float>&, float*);
template void elu_mlp_backward<double>(const EluMlp&, const double*, int, const double*, EluMlpCache<double>&, double*);

}  // namespace set
