#include "core/runtime/sharp_lights.h"

#include <algorithm>
#include <cmath>

#include "core/math/constants.h"
#include "core/srbf/gaussian.h"

namespace brt {

LightingSplit split_sharp_lights(const LobeSet& lighting, double transfer_bandwidth, int max_lights) {
  struct Group {
    Vec3 sum_direction;  // energy-weighted
    Rgb irradiance;
    std::vector<std::size_t> lobes;
  };
  std::vector<Group> groups;
  const double merge_cos = std::cos(kMergeDegrees * kPi / 180);
  std::vector<bool> sharp(lighting.size(), false);
  for (std::size_t i = 0; i < lighting.size(); ++i) {
    const Lobe& l = lighting[i];
    if (!(l.bandwidth > kSharpFactor * transfer_bandwidth) || !(luminance(l.weight) > 0)) continue;
    const Rgb e = gaussian_srbf_integral(l.bandwidth) * l.weight;
    auto g = std::find_if(groups.begin(), groups.end(),
                          [&](const Group& x) { return dot(normalized(x.sum_direction), l.centre) > merge_cos; });
    if (g == groups.end()) g = groups.insert(groups.end(), Group{});
    g->sum_direction = g->sum_direction + luminance(e) * l.centre;
    g->irradiance = g->irradiance + e;
    g->lobes.push_back(i);
  }
  // The brightest first (ties by first lobe: the same split every run).
  std::stable_sort(groups.begin(), groups.end(),
                   [](const Group& a, const Group& b) { return luminance(a.irradiance) > luminance(b.irradiance); });
  LightingSplit out;
  // A group far dimmer than the brightest (a glow lobe near a sun) is not worth a shadow ray
  // per hit: it stays in the smooth part.
  const double floor = groups.empty() ? 0 : kMinShare * luminance(groups[0].irradiance);
  for (std::size_t k = 0; k < groups.size() && static_cast<int>(k) < max_lights; ++k) {
    if (luminance(groups[k].irradiance) < floor) break;
    out.sharp.push_back({normalized(groups[k].sum_direction), groups[k].irradiance});
    for (std::size_t i : groups[k].lobes) sharp[i] = true;
  }
  for (std::size_t i = 0; i < lighting.size(); ++i) (sharp[i] ? out.sharp_lobes : out.smooth).push_back(lighting[i]);
  return out;
}

}  // namespace brt
