#pragma once
// Tile coordinates (s, t) to the four texels around them and their bilinear weights, with
// periodic wrap (texel (i, j) centred at ((i + 0.5)/W, (j + 0.5)/H)): the lookups of the
// light-weight table and of the VOTF field.
#include <cmath>
#include <cstddef>

namespace brt {

struct Texels {
  std::size_t x[4], y[4];
  double w[4];
};

inline Texels bilinear_texels(double s, double t, int width, int height) {
  const double x = (s - std::floor(s)) * width - 0.5, y = (t - std::floor(t)) * height - 0.5;
  const double x0 = std::floor(x), y0 = std::floor(y), fx = x - x0, fy = y - y0;
  // x0 and y0 lie in [-1, n - 1] (s and t wrapped to [0, 1) first): a neighbour wraps by
  // one period at most, without an integer division (two per texel, per lookup, per hit).
  auto wrap = [](double i, int n) {
    const int k = static_cast<int>(i);
    return static_cast<std::size_t>(k < 0 ? k + n : k >= n ? k - n : k);
  };
  Texels k;
  for (int c = 0; c < 4; ++c) {
    k.x[c] = wrap(x0 + (c & 1), width);
    k.y[c] = wrap(y0 + (c >> 1), height);
    k.w[c] = (c & 1 ? fx : 1 - fx) * (c >> 1 ? fy : 1 - fy);
  }
  return k;
}

}  // namespace brt
