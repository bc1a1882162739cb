// The transfer's SRBF projection (compressor/transfer/srbf_projection.h): a sum of the
// set's own lobes comes back as its coefficients; a smooth function is fitted within a
// small error; the lattice integrates as it should.
#include "compressor/transfer/srbf_projection.h"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include "core/math/constants.h"
#include "core/srbf/gaussian.h"

namespace brt {
namespace {

class SrbfProjection : public testing::TestWithParam<std::pair<int, int>> {};

TEST_P(SrbfProjection, RecoversTheSetsOwnLobesAndFitsSmoothFunctions) {
  const SrbfProjector p(GetParam().first, GetParam().second);
  const std::size_t k = p.lobe_count(), n = p.directions().size();
  ASSERT_EQ(k, static_cast<std::size_t>(GetParam().first));
  // Two functions: a known combination of lobes, and a smooth non-lobe function.
  Eigen::VectorXf weights(k);
  for (std::size_t j = 0; j < k; ++j) weights[static_cast<Eigen::Index>(j)] = static_cast<float>(std::sin(0.7 * j));
  Eigen::MatrixXf f(2, static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 w = p.directions()[i];
    double sum = 0;
    for (std::size_t j = 0; j < k; ++j)
      sum += weights[static_cast<Eigen::Index>(j)] * gaussian_srbf(w, p.centres()[j], p.bandwidth());
    f(0, static_cast<Eigen::Index>(i)) = static_cast<float>(sum);
    f(1, static_cast<Eigen::Index>(i)) = static_cast<float>(std::max(0.0, w.y) + 0.3 * w.x * w.z);
  }
  const Eigen::MatrixXf c = p.project(f);
  // Quadrature on the lattice and float arithmetic limit the recovery.
  const double coefficient_error = (c.row(0).transpose() - weights).norm() / weights.norm();
  EXPECT_LT(coefficient_error, 0.02);
  EXPECT_LT(p.relative_error(f.topRows(1), c.topRows(1)), 1e-3);
  EXPECT_LT(p.relative_error(f.bottomRows(1), c.bottomRows(1)), 0.05);
  // The lattice integrates a lobe: sum of G_k * 4 pi / N against the closed form.
  double integral = 0;
  for (const Vec3& w : p.directions()) integral += gaussian_srbf(w, p.centres()[5], p.bandwidth());
  EXPECT_NEAR(integral * 4 * kPi / n / gaussian_srbf_integral(p.bandwidth()), 1.0, 1e-4);
}

INSTANTIATE_TEST_SUITE_P(Sets, SrbfProjection, testing::Values(std::make_pair(162, 16384), std::make_pair(642, 32768)));

}  // namespace
}  // namespace brt
