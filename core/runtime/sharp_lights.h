#pragma once
// The sharp part of a lighting (docs/design.md, "Sharp light"): an SRBF transfer of
// bandwidth lambda_T cannot hold light narrower than its own lobes (at 642 lobes about
// 17 degrees wide, against a sun of half a degree), so its shadows come out smeared.
// Lobes more than kSharpFactor times narrower than the transfer's are taken out of the
// lighting the transfer shades and become delta lights: lobes within kMergeDegrees of each
// other merge into one (a sun fitted by several free lobes is one light), each at the
// energy-weighted mean of their centres with their whole integral (RGB, the irradiance
// they give a surface facing them). At most `max_lights`, the brightest, and none under
// kMinShare of the brightest (each costs a shadow ray per hit); the others stay in the
// smooth part. The renderer shades the lights with visibility it traces per hit.
#include <vector>

#include "core/srbf/lobe_set.h"

namespace brt {

struct SharpLight {
  Vec3 direction;  // unit, towards the light
  Rgb irradiance;  // at normal incidence
};

struct LightingSplit {
  LobeSet smooth;
  std::vector<SharpLight> sharp;
  LobeSet sharp_lobes;  // the lobes the sharp lights were made of
};

constexpr double kSharpFactor = 4;
constexpr double kMergeDegrees = 3;
constexpr double kMinShare = 0.05;  // of the brightest group's irradiance: dimmer groups stay smooth

LightingSplit split_sharp_lights(const LobeSet& lighting, double transfer_bandwidth, int max_lights);

}  // namespace brt
