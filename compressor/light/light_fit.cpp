#include "compressor/light/light_fit.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "compressor/light/lobe_weights.h"
#include "core/math/constants.h"
#include "core/sh/spherical_harmonics.h"
#include "core/sphere/icosphere.h"
#include "core/sphere/latlong.h"
#include "core/srbf/gaussian.h"
#include "core/util/error.h"

namespace brt {
namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

ShComparison compare_with_sh(const Image& map, const LightingReference& reference, int coefficients) {
  const auto start = std::chrono::steady_clock::now();
  ShComparison out;
  out.order = sh_order_for_count(coefficients);
  const ShCoefficients sh = sh_project_latlong(map, out.order);
  out.seconds = seconds_since(start);
  out.quality = reference.of_sh(sh);
  return out;
}

// A lobe far narrower than a pixel, eight sub-cells per lobe width across it: its pixel
// average is all in its pixel.
double pixel_lobe_bandwidth(int height) { return std::min(kMaxBandwidth, std::pow(8 * height / kPi, 2)); }

LobeSet joined(const LobeSet& a, const LobeSet& b) {
  LobeSet out = a;
  out.insert(out.end(), b.begin(), b.end());
  return out;
}

// Step 3: the joint energy-preserving weights of the uniform set and the free lobes.
LobeSet solve_jointly(const Image& map, const LobeSet& uniform, const std::vector<Rgb>& uniform_projections,
                      const LobeSet& free, const Rgb& energy) {
  const LobeSet lobes = joined(uniform, free);
  std::vector<Rgb> projections = uniform_projections;
  const std::vector<Rgb> free_projections = project_onto_lobes(map, free);
  projections.insert(projections.end(), free_projections.begin(), free_projections.end());
  return solve_lobe_weights(lobes, lobe_gram(lobes, map.width, map.height), projections, &energy);
}

// Step 4: free lobes the joint solve left without energy move onto the pixels the fit
// misses most (largest positive residual energy), one per pixel, as lobes far narrower
// than a pixel: through its pixel average such a lobe puts its energy in that pixel alone,
// so a few of them draw a sun of a few pixels as the map has it. Returns how many moved.
int move_dead_lobes_to_pixels(const Image& map, LobeSet& lobes, std::size_t first_free) {
  const double total = luminance(integrate(lobes));
  std::vector<std::size_t> dead;
  for (std::size_t k = first_free; k < lobes.size(); ++k)
    if (luminance(lobes[k].weight) * gaussian_srbf_integral(lobes[k].bandwidth) <= 1e-6 * total) dead.push_back(k);
  if (dead.empty()) return 0;
  const Image fit = render_latlong_average(lobes, map.width, map.height);
  const LatLongGrid grid{map.width, map.height};
  std::vector<std::pair<double, std::size_t>> missed;  // (residual energy, pixel)
  for (int y = 0; y < map.height; ++y)
    for (int x = 0; x < map.width; ++x) {
      const double e = grid.solid_angle(y) * (luminance(map.at(x, y)) - luminance(fit.at(x, y)));
      if (e > 0) missed.push_back({e, static_cast<std::size_t>(y) * map.width + x});
    }
  const std::size_t count = std::min(dead.size(), missed.size());
  std::partial_sort(missed.begin(), missed.begin() + count, missed.end(), [](const auto& a, const auto& b) {
    return a.first > b.first || (a.first == b.first && a.second < b.second);
  });
  const double bandwidth = pixel_lobe_bandwidth(map.height);
  for (std::size_t i = 0; i < count; ++i) {
    const int x = static_cast<int>(missed[i].second % map.width), y = static_cast<int>(missed[i].second / map.width);
    lobes[dead[i]] = {grid.direction(x, y), bandwidth, {}};
  }
  return static_cast<int>(count);
}

// Step 0: the map's sharp pixels (a sun, a lamp: brighter than kSharpPixelFactor times the
// map's mean radiance) become pixel lobes holding exactly their pixel's energy, the
// brightest first and at most `most`; the other steps fit what is left. Fitted instead, a
// lobe about a pixel wide is judged at pixel centres and not over its pixel: it took 11 %
// too much energy for a 1 degree sun at 256 x 128, from the sky around it, which then came
// out 26 % too dark wherever the sun is shadowed.
constexpr double kSharpPixelFactor = 100;

struct SharpPixels {
  LobeSet lobes;
  Image rest;  // the map with those pixels black
};

SharpPixels take_sharp_pixels(const Image& map, int most) {
  SharpPixels out{{}, map};
  const LatLongGrid grid{map.width, map.height};
  const double threshold = kSharpPixelFactor * luminance(latlong_energy(map)) / (4 * kPi);
  std::vector<std::pair<double, std::size_t>> bright;  // (luminance, pixel)
  for (int y = 0; y < map.height; ++y)
    for (int x = 0; x < map.width; ++x)
      if (luminance(map.at(x, y)) > threshold)
        bright.push_back({luminance(map.at(x, y)), static_cast<std::size_t>(y) * map.width + x});
  std::sort(bright.begin(), bright.end(), [](const auto& a, const auto& b) {
    return a.first > b.first || (a.first == b.first && a.second < b.second);
  });
  bright.resize(std::min(bright.size(), static_cast<std::size_t>(std::max(0, most))));
  const double bandwidth = pixel_lobe_bandwidth(map.height);
  for (const auto& [value, pixel] : bright) {
    const int x = static_cast<int>(pixel % map.width), y = static_cast<int>(pixel / map.width);
    const Rgb energy = grid.solid_angle(y) * map.at(x, y);
    out.lobes.push_back({grid.direction(x, y), bandwidth, (1 / gaussian_srbf_integral(bandwidth)) * energy});
    out.rest.set(x, y, {});
  }
  return out;
}

// What the uniform part of `lobes` (the first `count`) leaves of the map.
Image residual_of_uniform(const Image& map, const LobeSet& lobes, std::size_t count) {
  Image residual = render_latlong({lobes.begin(), lobes.begin() + count}, map.width, map.height);
  for (std::size_t i = 0; i < residual.rgb.size(); ++i) residual.rgb[i] = map.rgb[i] - residual.rgb[i];
  return residual;
}

}  // namespace

LightFit fit_lighting(const Image& map, const LightFitOptions& options) {
  LightFit fit;
  fit.level = icosphere_level_for_size(options.set_size);
  if (fit.level < 0)
    throw Error(fmt::format("--set {}: expected an icosphere size: 12, 42, 162, 642, 2562 or 10242", options.set_size));
  const int free_lobes = options.free == -1 ? std::min(64, options.set_size) : options.free;
  if (free_lobes < 0 || free_lobes > options.set_size)
    throw Error(fmt::format("--free {}: expected 0 (uniform set only) .. {} (the uniform set's size)", options.free,
                            options.set_size));
  const auto start = std::chrono::steady_clock::now();
  const LightingReference reference(map);
  const LobeSet uniform_set = uniform_lobes(fit.level);
  const Eigen::MatrixXd gram = lobe_gram(uniform_set, map.width, map.height);
  // The uniform set alone, fitted to the whole map: the baseline the report compares with.
  const Rgb map_energy = latlong_energy(map);
  fit.uniform = solve_lobe_weights(uniform_set, gram, project_onto_lobes(map, uniform_set), &map_energy);
  fit.uniform_seconds = seconds_since(start);
  fit.uniform_quality = reference.of_lobes(fit.uniform);
  fit.lobes = fit.uniform;
  fit.quality = fit.uniform_quality;
  if (free_lobes == 0) {
    fit.seconds = seconds_since(start);
    fit.sh = compare_with_sh(map, reference, static_cast<int>(fit.lobes.size()));
    return fit;
  }
  const SharpPixels sharp = take_sharp_pixels(map, free_lobes / 2);
  const Image& rest = sharp.rest;
  const Rgb energy = latlong_energy(rest);
  const std::vector<Rgb> uniform_projections = project_onto_lobes(rest, uniform_set);
  const LobeSet rest_uniform =
      sharp.lobes.empty() ? fit.uniform : solve_lobe_weights(uniform_set, gram, uniform_projections, &energy);
  const int fitted = free_lobes - static_cast<int>(sharp.lobes.size());  // at least 1
  RefineOptions first = options.refine_options;
  RefineStats stats;
  LobeSet free = refine_lobes(rest, brightest_lobes(rest_uniform, fitted), rest_uniform, first, &stats);
  fit.refine_stats = stats;
  fit.lobes = solve_jointly(rest, uniform_set, uniform_projections, free, energy);
  // Once more against what the uniform set leaves: the free lobes no longer need to
  // cover the broad sky.
  RefineOptions again = first;
  again.rounds = 1;
  const Image residual = residual_of_uniform(rest, fit.lobes, uniform_set.size());
  free =
      refine_lobes(residual, {fit.lobes.begin() + uniform_set.size(), fit.lobes.end()}, rest_uniform, again, &stats);
  fit.refine_stats.rounds += stats.rounds;
  fit.refine_stats.iterations += stats.iterations;
  fit.lobes = solve_jointly(rest, uniform_set, uniform_projections, free, energy);
  if (move_dead_lobes_to_pixels(rest, fit.lobes, uniform_set.size()) > 0)
    fit.lobes = solve_jointly(rest, uniform_set, uniform_projections,
                              {fit.lobes.begin() + uniform_set.size(), fit.lobes.end()}, energy);
  fit.lobes.insert(fit.lobes.end(), sharp.lobes.begin(), sharp.lobes.end());
  fit.free_count = free_lobes;
  fit.sharp_pixels = static_cast<int>(sharp.lobes.size());
  fit.quality = reference.of_lobes(fit.lobes);
  fit.seconds = seconds_since(start);
  fit.sh = compare_with_sh(map, reference, static_cast<int>(fit.lobes.size()));
  return fit;
}

}  // namespace brt
