// Splitting a lighting into the smooth part the transfer shades and sharp delta lights.
#include <gtest/gtest.h>

#include <cmath>

#include "core/math/constants.h"
#include "core/runtime/sharp_lights.h"
#include "core/srbf/gaussian.h"

namespace brt {
namespace {

Rgb integral(const Lobe& l) { return gaussian_srbf_integral(l.bandwidth) * l.weight; }

// A broad lobe stays smooth; two narrow lobes 1 degree apart (one sun) merge into one light
// with their whole integral at the energy-weighted mean of their centres; a third narrow
// lobe far away is a second light, dropped back into the smooth part when only one is
// allowed; a narrow lobe under 5 % of the sun's integral (a glow) stays smooth, not worth
// a shadow ray. Energy is conserved in every case.
TEST(SharpLights, NarrowLobesMergeIntoDeltaLightsKeepingTheirEnergy) {
  const double a = 1.0 * kPi / 180;
  const Lobe broad{{0, 1, 0}, 50, {1, 1, 1}};
  const Lobe sun1{{0, std::cos(0.3), std::sin(0.3)}, 5e4, {3e4, 3e4, 3e4}};
  const Lobe sun2{{0, std::cos(0.3 + a), std::sin(0.3 + a)}, 5e4, {1e4, 1e4, 1e4}};
  const Lobe other{{1, 0, 0}, 2e3, {500, 1000, 1500}};
  const Lobe glow{{0, 0, -1}, 2e3, {20, 20, 20}};  // 1 % of the sun
  const LobeSet lighting = {broad, sun1, sun2, other, glow};
  const double transfer_bandwidth = 61.45;
  const LightingSplit split = split_sharp_lights(lighting, transfer_bandwidth, 4);
  ASSERT_EQ(split.smooth.size(), 2u);
  EXPECT_EQ(split.smooth[0].bandwidth, 50);
  EXPECT_NEAR(split.smooth[1].centre.z, -1, 1e-12);  // the glow
  ASSERT_EQ(split.sharp.size(), 2u);
  const Rgb sun = integral(sun1) + integral(sun2);
  EXPECT_NEAR(split.sharp[0].irradiance.r, sun.r, 1e-9 * sun.r);  // the brightest first
  const Vec3 mean = normalized(0.75 * sun1.centre + 0.25 * sun2.centre);
  EXPECT_NEAR(dot(split.sharp[0].direction, mean), 1, 1e-12);
  EXPECT_NEAR(split.sharp[1].irradiance.b, integral(other).b, 1e-12);
  EXPECT_NEAR(split.sharp[1].direction.x, 1, 1e-12);
  const LightingSplit one = split_sharp_lights(lighting, transfer_bandwidth, 1);
  ASSERT_EQ(one.sharp.size(), 1u);
  ASSERT_EQ(one.smooth.size(), 3u);  // the broad lobe, the far one and the glow
  EXPECT_EQ(one.smooth[1].bandwidth, 2e3);
  const LightingSplit none = split_sharp_lights(lighting, transfer_bandwidth, 0);
  EXPECT_TRUE(none.sharp.empty());
  EXPECT_EQ(none.smooth.size(), lighting.size());
  // Lobes only 3x narrower than the transfer's are not sharp.
  EXPECT_TRUE(split_sharp_lights({Lobe{{0, 1, 0}, 3 * transfer_bandwidth, {1, 1, 1}}}, transfer_bandwidth, 4)
                  .sharp.empty());
}

}  // namespace
}  // namespace brt
