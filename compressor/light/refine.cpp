#include "compressor/light/refine.h"

#include <ceres/ceres.h>
#include <ceres/product_manifold.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "compressor/light/adaptive_samples.h"
#include "compressor/light/lobe_weights.h"
#include "core/math/constants.h"
#include "core/sphere/latlong.h"
#include "core/srbf/gaussian.h"
#include "core/util/progress.h"

namespace brt {
namespace {

constexpr int kSamplesPerChunk = 64;  // samples per Ceres residual block

// Parameters of one lobe as Ceres sees them: one block of centre (3, on the sphere),
// log-bandwidth (1) and RGB weight (3). One block per lobe keeps Ceres' block-sparse
// bookkeeping small.
struct LobeParameters {
  double p[7];
  Vec3 centre() const { return {p[0], p[1], p[2]}; }
  double bandwidth() const { return std::exp(p[3]); }
};
constexpr int kLogBandwidth = 3, kWeight = 4;
using LobeManifold = ceres::ProductManifold<ceres::SphereManifold<3>, ceres::EuclideanManifold<4>>;

// Residuals sqrt(solid angle) * (model - map) of a run of samples, in RGB, with analytic
// derivatives. Depends only on the lobes that can reach those samples.
class SampleChunkCost final : public ceres::CostFunction {
 public:
  SampleChunkCost(std::vector<SphereSample> samples, std::size_t lobe_count)
      : samples_(std::move(samples)), lobe_count_(lobe_count) {
    set_num_residuals(3 * static_cast<int>(samples_.size()));
    mutable_parameter_block_sizes()->assign(lobe_count_, 7);
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const int rows = num_residuals();
    if (jacobians)
      for (std::size_t j = 0; j < lobe_count_; ++j)
        if (jacobians[j]) std::fill_n(jacobians[j], rows * 7, 0.0);
    for (std::size_t s = 0; s < samples_.size(); ++s) {
      const SphereSample& sample = samples_[s];
      double model[3] = {0, 0, 0};
      for (std::size_t j = 0; j < lobe_count_; ++j) {
        const double* c = parameters[j];
        const double bandwidth = std::exp(c[kLogBandwidth]);
        const double* w = c + kWeight;
        const double d[3] = {sample.direction.x - c[0], sample.direction.y - c[1], sample.direction.z - c[2]};
        const double d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        const double g = std::exp(-0.5 * bandwidth * d2);
        for (int ch = 0; ch < 3; ++ch) model[ch] += w[ch] * g;
        if (!jacobians || !jacobians[j]) continue;
        const double sg = std::sqrt(sample.solid_angle) * g;
        for (int ch = 0; ch < 3; ++ch) {
          double* row = jacobians[j] + (3 * s + ch) * 7;
          // d/dc of -lambda |w - c|^2 / 2 is lambda (w - c); the manifold keeps c unit.
          for (int k = 0; k < 3; ++k) row[k] = sg * w[ch] * bandwidth * d[k];
          row[kLogBandwidth] = sg * w[ch] * (-0.5 * bandwidth * d2);
          row[kWeight + ch] = sg;
        }
      }
      const double target[3] = {sample.value.r, sample.value.g, sample.value.b};
      for (int ch = 0; ch < 3; ++ch) residuals[3 * s + ch] = std::sqrt(sample.solid_angle) * (model[ch] - target[ch]);
    }
    return true;
  }

 private:
  std::vector<SphereSample> samples_;
  std::size_t lobe_count_;
};

class ProgressCallback final : public ceres::IterationCallback {
 public:
  explicit ProgressCallback(Progress& progress) : progress_(progress) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    progress_.advance();
    return ceres::SOLVER_CONTINUE;
  }

 private:
  Progress& progress_;
};

// Whether a lobe can matter at a sample: generous, because the lobe moves and changes
// bandwidth during the solve (half its bandwidth, a 1e-8 cut-off, plus the
// sample's own extent).
bool lobe_reaches(const LobeParameters& lobe, const SphereSample& sample) {
  const double angle = gaussian_srbf_support_angle(0.5 * lobe.bandwidth(), 1e-8) + 2 * sample.radius;
  return angle >= kPi || angle_between(lobe.centre(), sample.direction) <= angle;
}

int solve_round(const std::vector<SphereSample>& samples, std::vector<LobeParameters>& lobes, int max_iterations,
                Progress& progress) {
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  LobeManifold manifold;
  for (LobeParameters& lobe : lobes) {
    problem.AddParameterBlock(lobe.p, 7, &manifold);
    problem.SetParameterLowerBound(lobe.p, kLogBandwidth, std::log(kMinBandwidth));
    problem.SetParameterUpperBound(lobe.p, kLogBandwidth, std::log(kMaxBandwidth));
    for (int c = 0; c < 3; ++c) problem.SetParameterLowerBound(lobe.p, kWeight + c, 0.0);
  }
  for (std::size_t first = 0; first < samples.size(); first += kSamplesPerChunk) {
    const std::size_t last = std::min(samples.size(), first + kSamplesPerChunk);
    std::vector<double*> blocks;
    for (LobeParameters& lobe : lobes) {
      const bool reaches = std::any_of(samples.begin() + first, samples.begin() + last,
                                       [&](const SphereSample& s) { return lobe_reaches(lobe, s); });
      if (!reaches) continue;
      blocks.push_back(lobe.p);
    }
    if (blocks.empty()) continue;
    auto* cost = new SampleChunkCost({samples.begin() + first, samples.begin() + last}, blocks.size());
    problem.AddResidualBlock(cost, nullptr, blocks);
  }
  ceres::Solver::Options options;
  options.max_num_iterations = max_iterations;
  // One thread: Ceres sums costs per thread, which would make the result depend on the
  // thread count.
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  options.linear_solver_type = ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)
                                   ? ceres::SPARSE_NORMAL_CHOLESKY
                                   : ceres::DENSE_QR;
  ProgressCallback callback(progress);
  options.callbacks.push_back(&callback);
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  return static_cast<int>(summary.iterations.size());
}

std::vector<LobeParameters> to_parameters(const LobeSet& lobes, double scale) {
  std::vector<LobeParameters> out;
  for (const Lobe& l : lobes)
    out.push_back({{l.centre.x, l.centre.y, l.centre.z, std::log(std::clamp(l.bandwidth, kMinBandwidth, kMaxBandwidth)),
                    l.weight.r / scale, l.weight.g / scale, l.weight.b / scale}});
  return out;
}

LobeSet to_lobes(const std::vector<LobeParameters>& parameters) {
  LobeSet out;
  for (const LobeParameters& p : parameters) out.push_back({normalized(p.centre()), p.bandwidth(), {}});
  return out;
}

}  // namespace

LobeSet brightest_lobes(const LobeSet& fit, int count) {
  std::vector<std::size_t> order(fit.size());
  std::iota(order.begin(), order.end(), 0);
  auto energy = [&](std::size_t k) { return luminance(fit[k].weight) * gaussian_srbf_integral(fit[k].bandwidth); };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return energy(a) > energy(b); });
  LobeSet out;
  for (int i = 0; i < count && i < static_cast<int>(order.size()); ++i) out.push_back(fit[order[i]]);
  return out;
}

namespace {

bool is_dead(const Lobe& lobe, double total_energy) {
  return luminance(lobe.weight) * gaussian_srbf_integral(lobe.bandwidth) <= 1e-9 * total_energy;
}

// Moves lobes that ended a round with no energy to where the fit misses most: the
// uniform-set lobes best correlated with the positive part of the residual, no two closer
// than two lobe spacings. Returns how many were moved.
int reseed_dead_lobes(const Image& map, const LobeSet& uniform_fit, LobeSet& lobes) {
  const double total = luminance(integrate(uniform_fit));
  std::vector<std::size_t> dead;
  for (std::size_t k = 0; k < lobes.size(); ++k)
    if (is_dead(lobes[k], total)) dead.push_back(k);
  if (dead.empty() || uniform_fit.size() < 2) return 0;
  Image residual = render_latlong(lobes, map.width, map.height);
  for (std::size_t i = 0; i < residual.rgb.size(); ++i) residual.rgb[i] = std::max(0.0f, map.rgb[i] - residual.rgb[i]);
  const std::vector<Rgb> correlation = project_onto_lobes(residual, uniform_fit);
  std::vector<std::size_t> order(uniform_fit.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return luminance(correlation[a]) > luminance(correlation[b]); });
  std::vector<Vec3> taken;
  std::size_t next = 0;
  int moved = 0;
  for (const std::size_t k : order) {
    if (next == dead.size() || luminance(correlation[k]) <= 0) break;
    const Lobe& candidate = uniform_fit[k];
    // Two widths at half maximum of the candidate lobe.
    const double spacing = 2 * std::sqrt(2 * std::log(2.0) / candidate.bandwidth);
    if (std::any_of(taken.begin(), taken.end(), [&](Vec3 c) { return angle_between(c, candidate.centre) < spacing; }))
      continue;
    taken.push_back(candidate.centre);
    lobes[dead[next++]] = {candidate.centre, candidate.bandwidth, {}};
    ++moved;
  }
  return moved;
}

}  // namespace

LobeSet refine_lobes(const Image& map, const LobeSet& initial, const LobeSet& uniform_fit, const RefineOptions& options,
                     RefineStats* stats) {
  LobeSet lobes = fit_lobe_weights(map, initial);
  const double norm = latlong_squared_norm(map);
  RefineStats local;
  if (norm > 0) {
    // Values are scaled to unit RMS radiance so that the solver's tolerances mean the same
    // for a dim interior and a 1e5 sun.
    const double scale = std::sqrt(norm / (4 * kPi));
    Image scaled = map;
    for (float& v : scaled.rgb) v = static_cast<float>(v / scale);
    const std::vector<SphereSample> samples = adaptive_samples(scaled, options.sample_budget);
    local.samples = static_cast<int>(samples.size());
    // Each round re-derives which lobes reach which samples, and starts lobes that died in
    // the previous one afresh where the fit misses most.
    const int rounds = options.rounds;
    Progress progress("refining " + std::to_string(lobes.size()) + " free lobes (Ceres)",
                      static_cast<std::size_t>(rounds) * (options.max_iterations + 1));
    for (int round = 0; round < rounds; ++round) {
      if (round > 0 && reseed_dead_lobes(map, uniform_fit, lobes) == 0) break;
      lobes = fit_lobe_weights(map, lobes);
      std::vector<LobeParameters> parameters = to_parameters(lobes, scale);
      local.iterations += solve_round(samples, parameters, options.max_iterations, progress);
      // The solve fixes where lobes sit and how wide they are; their weights are then set to
      // the exact optimum on the full-resolution map.
      lobes = fit_lobe_weights(map, to_lobes(parameters));
      ++local.rounds;
    }
  }
  if (stats) *stats = local;
  return lobes;
}

}  // namespace brt
