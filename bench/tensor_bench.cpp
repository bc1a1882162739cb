// Tensor compression on a BTF-shaped tensor, light x view x X x Y x RGB = 81 x 81 x 64 x 64 x 3
// float values (low-rank structure plus 1 % noise): N-SVD, CTA (32 clusters on the view
// mode) and K-CTA (K = 2). Each method runs in a fresh process of this program so that its
// peak memory (which includes the input tensor) is its own. The baseline, timed in the same
// process, is one pass over the data (the Gram matrix of the view mode).
//   brt_tensor_bench [--small]   (--small: 27 x 27 x 32 x 32 x 3, for a quick look)
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>

#include "compressor/tensor/cta.h"
#include "compressor/tensor/nsvd.h"
#include "core/tensor/clustered_tucker.h"
#include "core/tensor/tensor_ops.h"
#include "core/util/progress.h"

namespace brt {
namespace {

Tensor btf_like(const std::vector<std::size_t>& shape) {
  // A Tucker tensor with a 6x6x6x6x3 core and smooth (cosine plus noise) factors, then 1 %
  // noise: low-rank structure of a BTF's size, not a measured BTF.
  std::mt19937_64 rng(1);
  std::normal_distribution<double> normal;
  Tensor core({6, 6, 6, 6, 3});
  for (std::size_t i = 0; i < core.size(); ++i) core[i] = static_cast<float>(normal(rng) / (1 + i % 7));
  Tensor x = core;
  for (int m = 0; m < 5; ++m) {
    Eigen::MatrixXd u(shape[m], core.dim(m));
    for (Eigen::Index i = 0; i < u.rows(); ++i)
      for (Eigen::Index r = 0; r < u.cols(); ++r) u(i, r) = std::cos(0.1 * (r + 1) * i + r) + 0.3 * normal(rng);
    x = mode_product(x, u, m);
  }
  double norm = std::sqrt(x.squared_norm() / x.size());
  for (std::size_t i = 0; i < x.size(); ++i) x[i] += static_cast<float>(0.01 * norm * normal(rng));
  return x;
}

double relative_error(const Tensor& x, const ClusteredTucker& model) {
  const Tensor y = reconstruct(model);
  double d = 0;
  for (std::size_t i = 0; i < x.size(); ++i) d += (double(x[i]) - y[i]) * (double(x[i]) - y[i]);
  return std::sqrt(d / x.squared_norm());
}

// One method in this process: prints its figures as one line.
void run_method(const std::string& method, bool small) {
  const std::vector<std::size_t> shape =
      small ? std::vector<std::size_t>{27, 27, 32, 32, 3} : std::vector<std::size_t>{81, 81, 64, 64, 3};
  const Tensor x = btf_like(shape);
  const double raw_mb = x.size() * sizeof(float) / 1048576.0;
  TuckerOptions tucker;
  tucker.ranks = {8, 8, 8, 8, 3};
  ClusteredOptions clustered;
  clustered.tucker = tucker;
  clustered.tucker.ranks[1] = 4;  // per cluster
  clustered.mode = 1;
  clustered.clusters = small ? 8 : 32;
  clustered.k = method == "kcta" ? 2 : 1;
  auto start = std::chrono::steady_clock::now();
  const Eigen::MatrixXd gram = mode_gram(x, 1);
  const double pass = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  start = std::chrono::steady_clock::now();
  const ClusteredTucker model =
      method == "nsvd" ? fit_nsvd(x, tucker, 1)
                       : fit_clustered(x, clustered, method == "cta" ? TensorMethod::Cta : TensorMethod::Kcta);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const double peak_mb = usage.ru_maxrss / 1024.0;
  std::printf("%-6s %-14s %8.2f %9.1f %11.6f %8.1f %8.0f %6.2f %10zu\n", method.c_str(),
              shape_text(model.clusters[0].core.shape()).c_str(), seconds, seconds / pass, relative_error(x, model),
              double(x.size() * sizeof(float)) / model_bytes(model), peak_mb, peak_mb / raw_mb,
              element_multiply_adds(model));
}

}  // namespace
}  // namespace brt

int main(int argc, char** argv) {
  brt::Progress::set_enabled(false);
  const bool small = argc > 1 && std::strcmp(argv[argc - 1], "--small") == 0;
  if (argc > 2 && std::strcmp(argv[1], "--method") == 0) {
    brt::run_method(argv[2], small);
    return 0;
  }
  // Each method in a fresh process of this program, so that each peak memory is its own.
  std::printf("BTF-shaped tensor %s (float), clusters on the view mode (%d)\n",
              small ? "27x27x32x32x3" : "81x81x64x64x3", small ? 8 : 32);
  std::printf("%-6s %-14s %8s %9s %11s %8s %8s %6s %10s\n", "method", "core (1st)", "fit s", "/ 1 pass", "rel error",
              "ratio", "peak MB", "x raw", "madds/elem");
  std::fflush(stdout);
  char self[4096] = {};
  if (readlink("/proc/self/exe", self, sizeof self - 1) <= 0) return 1;
  for (const char* method : {"nsvd", "cta", "kcta"}) {
    const std::string command = std::string(self) + " --method " + method + (small ? " --small" : "");
    if (std::system(command.c_str()) != 0) std::fprintf(stderr, "%s failed\n", method);
  }
  return 0;
}
