#pragma once
// Real, orthonormal spherical harmonics up to order 30: the baseline SRBF fits are
// compared against. Y_l^0 = N P_l(cos theta); for m > 0, Y_l^m ~ cos(m phi) and
// Y_l^-m ~ sin(m phi) (no Condon-Shortley phase), with theta, phi as in latlong.h.
// Coefficient (l, m) is stored at index l (l + 1) + m.
#include <vector>

#include "core/image/image.h"
#include "core/math/vec3.h"

namespace brt {

constexpr int kMaxShOrder = 30;

inline int sh_count(int order) { return (order + 1) * (order + 1); }
inline int sh_index(int l, int m) { return l * (l + 1) + m; }

// The order whose coefficient count (L+1)^2 is nearest to `count` (lower on a tie),
// clamped to [0, kMaxShOrder].
int sh_order_for_count(int count);

// Fully normalised associated Legendre functions N_l^m P_l^m(cos theta), m >= 0, by the
// standard stable three-term recurrence in l; out[l (l + 1) / 2 + m].
void sh_legendre(int order, double cos_theta, double sin_theta, std::vector<double>& out);

// Every Y_l^m(w), l <= order, at their sh_index.
std::vector<double> sh_evaluate(int order, Vec3 w);

struct ShCoefficients {
  int order = 0;
  std::vector<Rgb> c;  // sh_count(order)
};

// Projection of a lat-long map, integrating with exact pixel solid angles.
ShCoefficients sh_project_latlong(const Image& map, int order);

// The band-limited function sampled at the pixel centres of a lat-long map.
Image sh_render_latlong(const ShCoefficients& sh, int width, int height);

}  // namespace brt
