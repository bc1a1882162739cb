// The transfer's SRBF projection (compressor/transfer/srbf_projection.h): a sum of the
// set's own lobes comes back as its coefficients; a smooth function is fitted within a
// small error; the lattice integrates as it should.
#include "compressor/transfer/srbf_projection.h"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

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

// inner_active (a sparse scatter, 16 or 4 rows at a time) and fold against project() on the
// same functions given at every direction, zero elsewhere: row counts that fill the blocks,
// leave remainders, or are narrower than one block.
TEST_P(SrbfProjection, ActiveIntegralsAndTheFoldedBasisMatchTheDenseProjection) {
  const SrbfProjector p(GetParam().first, GetParam().second);
  const Eigen::Index k = static_cast<Eigen::Index>(p.lobe_count());
  std::vector<std::uint32_t> active;
  for (std::uint32_t i = 0; i < p.directions().size(); ++i)
    if (p.directions()[i].y > 0.1 && p.directions()[i].x < 0.5) active.push_back(i);
  const Eigen::MatrixXf basis = Eigen::MatrixXf::Random(k, 7);
  for (const Eigen::Index rows : {1, 3, 5, 16, 21, 40}) {
    Eigen::MatrixXf f = Eigen::MatrixXf::Random(rows, static_cast<Eigen::Index>(active.size()));
    Eigen::MatrixXf full = Eigen::MatrixXf::Zero(rows, static_cast<Eigen::Index>(p.directions().size()));
    for (std::size_t a = 0; a < active.size(); ++a)
      full.col(static_cast<Eigen::Index>(active[a])) = f.col(static_cast<Eigen::Index>(a));
    const Eigen::MatrixXf expected = (p.project(full).cast<double>() * p.gram()).cast<float>();
    const Eigen::MatrixXf inner = p.inner_active(f, active);
    ASSERT_EQ(inner.rows(), rows);
    EXPECT_LT((inner - expected).norm(), 1e-3 * expected.norm()) << rows << " rows";
    SrbfProjector::RowMatrix gathered(static_cast<Eigen::Index>(active.size()), basis.cols());
    const SrbfProjector::RowMatrix folded = p.fold(basis);
    for (std::size_t a = 0; a < active.size(); ++a)
      gathered.row(static_cast<Eigen::Index>(a)) = folded.row(static_cast<Eigen::Index>(active[a]));
    const Eigen::MatrixXf reduced = f * gathered, expected_reduced = inner * basis;
    EXPECT_LT((reduced - expected_reduced).norm(), 1e-4 * expected_reduced.norm()) << rows << " rows";
  }
}

INSTANTIATE_TEST_SUITE_P(Sets, SrbfProjection, testing::Values(std::make_pair(162, 16384), std::make_pair(642, 32768)));

}  // namespace
}  // namespace brt
