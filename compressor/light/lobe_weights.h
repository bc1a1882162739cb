#pragma once
// Linear SRBF fitting: given lobe centres and bandwidths, the RGB weights that minimise the
// solid-angle weighted L2 distance to a lat-long map, subject to weights >= 0. The normal
// equations use the analytic product integrals for the Gram matrix and a pixel quadrature
// with exact solid angles for the projections of the map.
#include <vector>

#include "core/image/image.h"
#include "core/srbf/lobe_set.h"

namespace brt {

// The uniform lobe set of an icosphere level (weights zero).
LobeSet uniform_lobes(int level);

// b_k = sum over pixels of solid angle * map * G_k, for every lobe.
std::vector<Rgb> project_onto_lobes(const Image& map, const LobeSet& lobes);

// `lobes` with their weights replaced by the non-negative least-squares optimum (a warning
// on stderr if the solver hit its iteration limit).
LobeSet fit_lobe_weights(const Image& map, LobeSet lobes);

}  // namespace brt
