#pragma once
// Linear SRBF fitting: given lobe centres and bandwidths, the RGB weights that minimise the
// solid-angle weighted L2 distance to a lat-long map, subject to weights >= 0 (and, for
// lighting, to the map's total energy). The normal equations use the analytic product
// integrals for the Gram matrix and pixel quadrature for the projections of the map, with
// each pixel's average of a lobe (so lobes narrower than a pixel project correctly).
#include <Eigen/Core>
#include <vector>

#include "core/image/image.h"
#include "core/srbf/lobe_set.h"

namespace brt {

// The uniform lobe set of an icosphere level (weights zero).
LobeSet uniform_lobes(int level);

// The Gram matrix of the fit's metric on a width x height map: the distance between the
// map's pixels and the lobes' pixel averages. For lobes wide against a pixel that is the
// analytic product integral; a lobe narrower than that (lobe_subsamples > 1) is seen only
// through its pixel averages, so its rows are sums over its pixels. With the analytic
// product integral instead, a sun narrower than a pixel would get a fraction of its weight.
Eigen::MatrixXd lobe_gram(const LobeSet& lobes, int width, int height);

// b_k = integral of map * G_k (the map constant over each pixel), for every lobe.
std::vector<Rgb> project_onto_lobes(const Image& map, const LobeSet& lobes);

// sum over pixels of solid angle * map: the map's energy per channel.
Rgb latlong_energy(const Image& map);

// `lobes` with their weights replaced by the non-negative least-squares optimum (a warning
// on stderr if the solver hit its iteration limit).
LobeSet fit_lobe_weights(const Image& map, LobeSet lobes);

// The same from a precomputed Gram matrix and projections; with `energy`, the weights also
// satisfy sum_k w_k integral(G_k) = energy per channel exactly (see solve_nnls_with_sum).
LobeSet solve_lobe_weights(LobeSet lobes, const Eigen::MatrixXd& gram, const std::vector<Rgb>& projections,
                           const Rgb* energy = nullptr);

}  // namespace brt
