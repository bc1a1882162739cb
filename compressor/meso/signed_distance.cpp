#include "compressor/meso/signed_distance.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace brt {
namespace {

// Squared Euclidean distance transform in 1D (Felzenszwalb and Huttenlocher 2012): the
// lower envelope of parabolas rooted at each sample.
void distance_1d(const std::vector<double>& f, std::vector<double>& d) {
  const int n = static_cast<int>(f.size());
  std::vector<int> v(n);
  std::vector<double> z(n + 1);
  auto intersection = [&](int q, int p) { return ((f[q] + q * q) - (f[p] + p * p)) / (2.0 * q - 2.0 * p); };
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  for (int q = 1; q < n; ++q) {
    double s = intersection(q, v[k]);
    while (s <= z[k]) s = intersection(q, v[--k]);  // z[0] = -inf stops this
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    d[q] = (q - v[k]) * (q - v[k]) + f[v[k]];
  }
}

// Distance from every texel to the nearest texel where `target` holds, on the periodic
// grid (computed on a 3 x 3 repetition and read back from its centre).
std::vector<double> distance_to(const std::vector<bool>& mask, int w, int h, bool target) {
  const int W = 3 * w, H = 3 * h;
  const double inf = 1e20;
  std::vector<double> grid(static_cast<std::size_t>(W) * H);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      grid[static_cast<std::size_t>(y) * W + x] = mask[(y % h) * w + (x % w)] == target ? 0 : inf;
  std::vector<double> f, d;
  for (int x = 0; x < W; ++x) {  // columns
    f.resize(H);
    d.resize(H);
    for (int y = 0; y < H; ++y) f[y] = grid[static_cast<std::size_t>(y) * W + x];
    distance_1d(f, d);
    for (int y = 0; y < H; ++y) grid[static_cast<std::size_t>(y) * W + x] = d[y];
  }
  for (int y = 0; y < H; ++y) {  // rows
    f.assign(grid.begin() + static_cast<std::ptrdiff_t>(y) * W, grid.begin() + static_cast<std::ptrdiff_t>(y + 1) * W);
    d.resize(W);
    distance_1d(f, d);
    std::copy(d.begin(), d.end(), grid.begin() + static_cast<std::ptrdiff_t>(y) * W);
  }
  std::vector<double> out(static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      out[static_cast<std::size_t>(y) * w + x] = std::sqrt(grid[static_cast<std::size_t>(y + h) * W + x + w]);
  return out;
}

}  // namespace

std::vector<float> periodic_signed_distance(const std::vector<bool>& mask, int w, int h, float limit) {
  const bool any_covered = std::find(mask.begin(), mask.end(), true) != mask.end();
  const bool any_open = std::find(mask.begin(), mask.end(), false) != mask.end();
  std::vector<float> out(mask.size());
  if (!any_open || !any_covered) {
    std::fill(out.begin(), out.end(), any_open ? -limit : limit);
    return out;
  }
  const std::vector<double> to_open = distance_to(mask, w, h, false), to_covered = distance_to(mask, w, h, true);
  for (std::size_t i = 0; i < mask.size(); ++i) {
    const double d = mask[i] ? to_open[i] - 0.5 : -(to_covered[i] - 0.5);
    out[i] = static_cast<float>(std::clamp(d, -static_cast<double>(limit), static_cast<double>(limit)));
  }
  return out;
}

}  // namespace brt
