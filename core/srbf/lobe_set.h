#pragma once
// A spherical function as a weighted sum of Gaussian SRBF lobes with RGB weights.
#include <vector>

#include "core/image/image.h"
#include "core/math/rotation.h"
#include "core/math/vec3.h"

namespace brt {

struct Lobe {
  Vec3 centre;           // unit
  double bandwidth = 1;  // lambda > 0
  Rgb weight;
};

using LobeSet = std::vector<Lobe>;

// Lobe values below this are treated as zero when evaluating many directions; the
// truncation changes a result by less than 1e-14 of the lobe's peak.
constexpr double kLobeCutoff = 1e-14;

Rgb evaluate(const LobeSet& lobes, Vec3 w);

// The integral of the whole function over the sphere.
Rgb integrate(const LobeSet& lobes);

// The same function turned by `rotation`: result(R w) == original(w).
LobeSet rotated(const LobeSet& lobes, const Rotation& rotation);

// Where a lobe is above kLobeCutoff on a lat-long map of `height` rows: the rows it can
// touch, and the largest squared chord |w - centre|^2 at which it still counts.
struct LobeSupport {
  int first_row = 0, last_row = 0;
  double max_chord_squared = 0;
};
LobeSupport lobe_support(const Lobe& lobe, int height);

// Sub-samples per pixel side that a lobe's pixel average needs on a map of `height` rows:
// 1 (the pixel centre is enough) for lobes of two pixels' width or more, else 3 to 32 (a
// sun of lambda 1e6).
int lobe_subsamples(double bandwidth, int height);

// A pixel and the average of a lobe's kernel (weight 1) over it.
struct LobePixel {
  int x = 0, y = 0;
  double average = 0;
};

// The pixels a lobe reaches, each with its kernel's average over n x n equal-area sub-cells
// (n = lobe_subsamples), so that the averages times the pixels' solid angles sum to the
// lobe's integral however narrow it is. Meant for narrow lobes: a wide one visits every
// pixel of its support.
std::vector<LobePixel> lobe_pixel_averages(const Lobe& lobe, int width, int height);

// The function averaged over every pixel of a width x height lat-long map: an honest
// picture of the fit (a lobe narrower than a pixel keeps its energy in that pixel). Lobes
// wide against a pixel are sampled at the pixel centre, as in render_latlong.
Image render_latlong_average(const LobeSet& lobes, int width, int height);

// The function sampled at the pixel centres of a width x height lat-long map. Parallel over
// rows; every pixel sums its lobes in index order, so the result does not depend on the
// thread count.
Image render_latlong(const LobeSet& lobes, int width, int height);

}  // namespace brt
