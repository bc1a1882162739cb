#include "compressor/light/refine.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "compressor/light/lobe_weights.h"
#include "core/sphere/latlong.h"
#include "core/srbf/gaussian.h"
#include "core/util/progress.h"

namespace brt {
namespace {

constexpr int kBlock = 8;           // pixels per side of a merged sample block
constexpr int kSamplesPerChunk = 16;  // samples per Ceres residual block

struct Sample {
  Vec3 direction;
  double sqrt_weight;  // sqrt of the solid angle it stands for
  Rgb value;
  double radius;  // angular radius of the area it stands for
};

struct Block {
  int x0, y0, x1, y1;
  double merge_loss;  // energy lost by merging: sum of solid angle * |f - mean|^2
  Sample merged;
};

Block make_block(const Image& map, const LatLongGrid& grid, int x0, int y0) {
  Block b{x0, y0, std::min(x0 + kBlock, map.width), std::min(y0 + kBlock, map.height), 0, {}};
  double area = 0;
  Vec3 centroid;
  Rgb mean;
  for (int y = b.y0; y < b.y1; ++y)
    for (int x = b.x0; x < b.x1; ++x) {
      const double omega = grid.solid_angle(y);
      area += omega;
      centroid = centroid + omega * grid.direction(x, y);
      mean += omega * map.at(x, y);
    }
  mean = (1.0 / area) * mean;
  for (int y = b.y0; y < b.y1; ++y)
    for (int x = b.x0; x < b.x1; ++x) b.merge_loss += grid.solid_angle(y) * sum_of_squares(map.at(x, y) - mean);
  const double radius = M_PI * std::max(b.x1 - b.x0, b.y1 - b.y0) / map.height;
  b.merged = {normalized(centroid), std::sqrt(area), mean, radius};
  return b;
}

std::vector<Sample> adaptive_samples(const Image& map, int budget) {
  const LatLongGrid grid{map.width, map.height};
  std::vector<Block> blocks;
  for (int y = 0; y < map.height; y += kBlock)
    for (int x = 0; x < map.width; x += kBlock) blocks.push_back(make_block(map, grid, x, y));
  std::vector<std::size_t> order(blocks.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return blocks[a].merge_loss > blocks[b].merge_loss; });
  std::vector<char> split(blocks.size(), 0);
  long long count = static_cast<long long>(blocks.size());
  for (const std::size_t i : order) {
    const Block& b = blocks[i];
    const long long extra = static_cast<long long>(b.x1 - b.x0) * (b.y1 - b.y0) - 1;
    if (b.merge_loss <= 0 || count + extra > budget) continue;
    split[i] = 1;
    count += extra;
  }
  std::vector<Sample> samples;
  const double pixel_radius = M_PI / map.height;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const Block& b = blocks[i];
    if (!split[i]) {
      samples.push_back(b.merged);
      continue;
    }
    for (int y = b.y0; y < b.y1; ++y)
      for (int x = b.x0; x < b.x1; ++x)
        samples.push_back({grid.direction(x, y), std::sqrt(grid.solid_angle(y)), map.at(x, y), pixel_radius});
  }
  return samples;
}

// Parameters of one lobe as Ceres sees them.
struct LobeParameters {
  double centre[3];
  double log_bandwidth[1];
  double weight[3];
};

// Residuals sqrt(solid angle) * (model - map) of a run of samples, in RGB, with analytic
// derivatives. Depends only on the lobes that can reach those samples.
class SampleChunkCost final : public ceres::CostFunction {
 public:
  SampleChunkCost(std::vector<Sample> samples, std::size_t lobe_count)
      : samples_(std::move(samples)), lobe_count_(lobe_count) {
    set_num_residuals(3 * static_cast<int>(samples_.size()));
    for (std::size_t j = 0; j < lobe_count_; ++j) {
      mutable_parameter_block_sizes()->push_back(3);
      mutable_parameter_block_sizes()->push_back(1);
      mutable_parameter_block_sizes()->push_back(3);
    }
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const int rows = num_residuals();
    if (jacobians)
      for (std::size_t b = 0; b < 3 * lobe_count_; ++b)
        if (jacobians[b]) std::fill_n(jacobians[b], rows * parameter_block_sizes()[b], 0.0);
    for (std::size_t s = 0; s < samples_.size(); ++s) {
      const Sample& sample = samples_[s];
      double model[3] = {0, 0, 0};
      for (std::size_t j = 0; j < lobe_count_; ++j) {
        const double* c = parameters[3 * j];
        const double bandwidth = std::exp(parameters[3 * j + 1][0]);
        const double* w = parameters[3 * j + 2];
        const double d[3] = {sample.direction.x - c[0], sample.direction.y - c[1], sample.direction.z - c[2]};
        const double d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        const double g = std::exp(-0.5 * bandwidth * d2);
        for (int ch = 0; ch < 3; ++ch) model[ch] += w[ch] * g;
        if (!jacobians) continue;
        const double sg = sample.sqrt_weight * g;
        for (int ch = 0; ch < 3; ++ch) {
          const int row = 3 * static_cast<int>(s) + ch;
          // d/dc of -lambda |w - c|^2 / 2 is lambda (w - c); the manifold keeps c unit.
          if (double* jc = jacobians[3 * j])
            for (int k = 0; k < 3; ++k) jc[row * 3 + k] = sg * w[ch] * bandwidth * d[k];
          if (double* jl = jacobians[3 * j + 1]) jl[row] = sg * w[ch] * (-0.5 * bandwidth * d2);
          if (double* jw = jacobians[3 * j + 2]) jw[row * 3 + ch] = sg;
        }
      }
      const double target[3] = {sample.value.r, sample.value.g, sample.value.b};
      for (int ch = 0; ch < 3; ++ch) residuals[3 * s + ch] = sample.sqrt_weight * (model[ch] - target[ch]);
    }
    return true;
  }

 private:
  std::vector<Sample> samples_;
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
bool lobe_reaches(const LobeParameters& lobe, const Sample& sample) {
  const double angle =
      gaussian_srbf_support_angle(0.5 * std::exp(lobe.log_bandwidth[0]), 1e-8) + 2 * sample.radius;
  if (angle >= M_PI) return true;
  const Vec3 c{lobe.centre[0], lobe.centre[1], lobe.centre[2]};
  return angle_between(c, sample.direction) <= angle;
}

int solve_round(const std::vector<Sample>& samples, std::vector<LobeParameters>& lobes,
                int max_iterations, Progress& progress) {
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  ceres::SphereManifold<3> sphere;
  for (LobeParameters& lobe : lobes) {
    problem.AddParameterBlock(lobe.centre, 3, &sphere);
    problem.AddParameterBlock(lobe.log_bandwidth, 1);
    problem.SetParameterLowerBound(lobe.log_bandwidth, 0, std::log(kMinBandwidth));
    problem.SetParameterUpperBound(lobe.log_bandwidth, 0, std::log(kMaxBandwidth));
    problem.AddParameterBlock(lobe.weight, 3);
    for (int c = 0; c < 3; ++c) problem.SetParameterLowerBound(lobe.weight, c, 0.0);
  }
  for (std::size_t first = 0; first < samples.size(); first += kSamplesPerChunk) {
    const std::size_t last = std::min(samples.size(), first + kSamplesPerChunk);
    std::vector<double*> blocks;
    for (LobeParameters& lobe : lobes) {
      const bool reaches = std::any_of(samples.begin() + first, samples.begin() + last,
                                       [&](const Sample& s) { return lobe_reaches(lobe, s); });
      if (!reaches) continue;
      blocks.insert(blocks.end(), {lobe.centre, lobe.log_bandwidth, lobe.weight});
    }
    if (blocks.empty()) continue;
    auto* cost = new SampleChunkCost({samples.begin() + first, samples.begin() + last}, blocks.size() / 3);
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
    out.push_back({{l.centre.x, l.centre.y, l.centre.z},
                   {std::log(std::clamp(l.bandwidth, kMinBandwidth, kMaxBandwidth))},
                   {l.weight.r / scale, l.weight.g / scale, l.weight.b / scale}});
  return out;
}

LobeSet to_lobes(const std::vector<LobeParameters>& parameters) {
  LobeSet out;
  for (const LobeParameters& p : parameters)
    out.push_back({normalized({p.centre[0], p.centre[1], p.centre[2]}), std::exp(p.log_bandwidth[0]), {}});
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

LobeSet refine_lobes(const Image& map, const LobeSet& uniform_fit, const RefineOptions& options,
                     RefineStats* stats) {
  LobeSet lobes = fit_lobe_weights(map, brightest_lobes(uniform_fit, options.lobes));
  const double norm = latlong_squared_norm(map);
  RefineStats local;
  if (norm > 0) {
    // Values are scaled to unit RMS radiance so that the solver's tolerances mean the same
    // for a dim interior and a 1e5 sun.
    const double scale = std::sqrt(norm / (4 * M_PI));
    Image scaled = map;
    for (float& v : scaled.rgb) v = static_cast<float>(v / scale);
    const std::vector<Sample> samples = adaptive_samples(scaled, options.sample_budget);
    local.samples = static_cast<int>(samples.size());
    constexpr int kRounds = 2;  // the second round re-derives which lobes reach which samples
    Progress progress("refining " + std::to_string(lobes.size()) + " free lobes (Ceres)",
                      static_cast<std::size_t>(kRounds) * (options.max_iterations + 1));
    for (int round = 0; round < kRounds; ++round) {
      std::vector<LobeParameters> parameters = to_parameters(lobes, scale);
      local.iterations += solve_round(samples, parameters, options.max_iterations, progress);
      // The solve fixes where lobes sit and how wide they are; their weights are then set to
      // the exact optimum on the full-resolution map.
      lobes = fit_lobe_weights(map, to_lobes(parameters));
    }
  }
  if (stats) *stats = local;
  return lobes;
}

}  // namespace brt
