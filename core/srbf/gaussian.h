#pragma once
// The Gaussian spherical radial basis function G(w; xi, lambda) = exp(lambda (w.xi - 1))
// and its closed-form integrals. Every function here is finite and accurate to a few ulps
// of relative error for unit vectors and lambda in [1e-6, 1e6] (and far beyond): they are
// written in forms that avoid cancellation (see gaussian.cpp).
#include "core/math/vec3.h"

namespace brt {

// Bandwidths outside this range are refused by the fitters; the kernels themselves stay
// finite for any positive bandwidth.
constexpr double kMinBandwidth = 1e-6;
constexpr double kMaxBandwidth = 1e6;

// G(w; xi, lambda) for unit w and xi. Uses |w - xi|^2 / 2 = 1 - w.xi, which keeps full
// precision near the lobe centre where lambda is huge.
double gaussian_srbf(Vec3 w, Vec3 centre, double bandwidth);

// The integral of G over the sphere: 2 pi (1 - e^{-2 lambda}) / lambda.
double gaussian_srbf_integral(double bandwidth);

// The integral over the sphere of G1 * G2, r = |l1 xi1 + l2 xi2|:
// 2 pi (e^{r - l1 - l2} - e^{-r - l1 - l2}) / r.
double gaussian_srbf_product_integral(Vec3 centre1, double bandwidth1, Vec3 centre2, double bandwidth2);

// The integral over the sphere of G(w; xi, lambda) max(0, w.n), where cos_angle = n.xi: a
// lobe of light seen by a clamped cosine (irradiance at normal n). The azimuth about xi is
// integrated in closed form; the polar angle by Gauss-Legendre panels in sqrt(lambda (1 - w.xi)),
// split where the horizon of n enters the rings. Relative accuracy 1e-6 or better for lambda
// in [1e-6, 1e6]; tends to 2 pi max(0, cos_angle) / lambda for sharp lobes and to pi for flat ones.
double gaussian_srbf_clamped_cosine_integral(double cos_angle, double bandwidth);

// The angle from the centre beyond which G < `threshold` (pi when G never gets that small).
double gaussian_srbf_support_angle(double bandwidth, double threshold);

}  // namespace brt
