#pragma once
// The reflectance models of the path tracer and the meso-structure simulator, in the local
// frame of the surface (z = normal; both directions point away from the surface).
//   lambert:   albedo / pi
//   conductor: GGX microfacets (alpha = roughness), Schlick Fresnel with F0 = specular,
//              height-correlated Smith masking, visible-normal sampling (Heitz 2018)
//   coated:    a dielectric GGX coat (index of refraction ior, exact Fresnel) over a
//              Lambert base: f = f_coat + (1 - F(cos_i)) (1 - F(cos_o)) albedo / pi.
//              Light reflected inside the coat is dropped, so it never gains energy.
// Surfaces are two-sided: directions below the horizon (z <= 0) give zero.
#include "core/math/vec3.h"

namespace brt {

struct Bsdf {
  enum class Type { lambert, conductor, coated };
  Type type = Type::lambert;
  Rgb albedo{0.8, 0.8, 0.8};
  Rgb specular{1, 1, 1};
  double roughness = 0.2;  // GGX alpha, clamped to [1e-3, 1]
  double ior = 1.5;
};

struct BsdfSample {
  Vec3 wi;
  Rgb weight;  // f * cos / pdf
  double pdf = 0;
  bool valid = false;
};

// f(wo, wi) * cos(theta_i).
Rgb bsdf_eval(const Bsdf& bsdf, Vec3 wo, Vec3 wi);
// Solid-angle density of bsdf_sample producing wi.
double bsdf_pdf(const Bsdf& bsdf, Vec3 wo, Vec3 wi);
// u: three uniform numbers in [0, 1).
BsdfSample bsdf_sample(const Bsdf& bsdf, Vec3 wo, const double u[3]);

// Unpolarised Fresnel reflectance of a dielectric interface seen from outside (eta = ior).
double fresnel_dielectric(double cos_theta, double eta);

}  // namespace brt
