#include "core/trace/bsdf.h"
#include "core/math/constants.h"

#include <algorithm>
#include <cmath>

namespace brt {
namespace {

// Directions this close to the horizon carry no measurable energy and make 1/cos blow up.
constexpr double kMinCos = 1e-9;

double alpha_of(const Bsdf& b) { return std::clamp(b.roughness, 1e-3, 1.0); }

double ggx_d(Vec3 h, double a) {
  const double a2 = a * a, x = (h.x * h.x + h.y * h.y) / a2 + h.z * h.z;
  return 1.0 / (kPi * a2 * x * x);
}

double smith_lambda(Vec3 w, double a) {
  const double z2 = w.z * w.z, t2 = std::max(0.0, 1.0 - z2) / std::max(z2, 1e-300);
  return 0.5 * (std::sqrt(1.0 + a * a * t2) - 1.0);
}

double smith_g1(Vec3 w, double a) { return 1.0 / (1.0 + smith_lambda(w, a)); }
double smith_g2(Vec3 wo, Vec3 wi, double a) { return 1.0 / (1.0 + smith_lambda(wo, a) + smith_lambda(wi, a)); }

Vec3 sample_visible_normal(Vec3 wo, double a, double u1, double u2) {
  const Vec3 vh = normalized(Vec3{a * wo.x, a * wo.y, wo.z});
  const double len2 = vh.x * vh.x + vh.y * vh.y;
  const Vec3 t1 = len2 > 0 ? (1.0 / std::sqrt(len2)) * Vec3{-vh.y, vh.x, 0} : Vec3{1, 0, 0};
  const Vec3 t2 = cross(vh, t1);
  const double r = std::sqrt(u1), phi = 2 * kPi * u2, cos_phi = std::cos(phi), sin_phi = std::sin(phi);
  const double p1 = r * cos_phi, s = 0.5 * (1.0 + vh.z);
  const double p2 = (1.0 - s) * std::sqrt(std::max(0.0, 1.0 - p1 * p1)) + s * r * sin_phi;
  const Vec3 nh = p1 * t1 + p2 * t2 + std::sqrt(std::max(0.0, 1.0 - p1 * p1 - p2 * p2)) * vh;
  return normalized(Vec3{a * nh.x, a * nh.y, std::max(1e-12, nh.z)});
}

Rgb schlick(Rgb f0, double cos_d) {
  const double m = std::pow(std::clamp(1.0 - cos_d, 0.0, 1.0), 5.0);
  return {f0.r + (1 - f0.r) * m, f0.g + (1 - f0.g) * m, f0.b + (1 - f0.b) * m};
}

// D G2 / (4 cos_o cos_i) * cos_i, without Fresnel.
double microfacet_term(Vec3 wo, Vec3 wi, Vec3 h, double a) { return ggx_d(h, a) * smith_g2(wo, wi, a) / (4.0 * wo.z); }

double microfacet_pdf(Vec3 wo, Vec3 h, double a) { return ggx_d(h, a) * smith_g1(wo, a) / (4.0 * wo.z); }

Rgb scale(Rgb c, double s) { return s * c; }

// Probability of sampling the coat rather than the base.
double coat_probability(const Bsdf& b, Vec3 wo) {
  const double f = fresnel_dielectric(wo.z, b.ior);
  const double base = (1 - f) * std::max({b.albedo.r, b.albedo.g, b.albedo.b});
  return std::clamp(f / (f + base + 1e-300), 0.05, 1.0);
}

}  // namespace

double fresnel_dielectric(double cos_i, double eta) {
  cos_i = std::clamp(cos_i, 0.0, 1.0);
  const double sin_t2 = (1.0 - cos_i * cos_i) / (eta * eta);
  if (sin_t2 >= 1.0) return 1.0;
  const double cos_t = std::sqrt(1.0 - sin_t2);
  const double rs = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
  const double rp = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
  return 0.5 * (rs * rs + rp * rp);
}

Rgb bsdf_eval(const Bsdf& b, Vec3 wo, Vec3 wi) {
  if (wo.z <= kMinCos || wi.z <= kMinCos) return {};
  if (b.type == Bsdf::Type::lambert) return scale(b.albedo, wi.z / kPi);
  const double a = alpha_of(b);
  const Vec3 h = normalized(wo + wi);
  const double m = microfacet_term(wo, wi, h, a);
  if (b.type == Bsdf::Type::conductor) return scale(schlick(b.specular, dot(wo, h)), m);
  const double fo = fresnel_dielectric(wo.z, b.ior), fi = fresnel_dielectric(wi.z, b.ior);
  const double coat = fresnel_dielectric(dot(wo, h), b.ior) * m;
  return Rgb{coat, coat, coat} + scale(b.albedo, (1 - fo) * (1 - fi) * wi.z / kPi);
}

double bsdf_pdf(const Bsdf& b, Vec3 wo, Vec3 wi) {
  if (wo.z <= kMinCos || wi.z <= kMinCos) return 0;
  if (b.type == Bsdf::Type::lambert) return wi.z / kPi;
  const double a = alpha_of(b);
  const double spec = microfacet_pdf(wo, normalized(wo + wi), a);
  if (b.type == Bsdf::Type::conductor) return spec;
  const double p = coat_probability(b, wo);
  return p * spec + (1 - p) * wi.z / kPi;
}

BsdfSample bsdf_sample(const Bsdf& b, Vec3 wo, const double u[3]) {
  BsdfSample s;
  if (wo.z <= kMinCos) return s;
  auto cosine_direction = [&](double u1, double u2) {
    const double r = std::sqrt(u1), phi = 2 * kPi * u2;
    return Vec3{r * std::cos(phi), r * std::sin(phi), std::sqrt(std::max(0.0, 1.0 - u1))};
  };
  if (b.type == Bsdf::Type::lambert) {
    s.wi = cosine_direction(u[0], u[1]);
  } else if (b.type == Bsdf::Type::conductor || u[2] < coat_probability(b, wo)) {
    const Vec3 h = sample_visible_normal(wo, alpha_of(b), u[0], u[1]);
    s.wi = 2.0 * dot(wo, h) * h - wo;
  } else {
    s.wi = cosine_direction(u[0], u[1]);
  }
  s.pdf = bsdf_pdf(b, wo, s.wi);
  if (s.pdf <= 0 || s.wi.z <= kMinCos) return s;
  s.weight = scale(bsdf_eval(b, wo, s.wi), 1.0 / s.pdf);
  s.valid = true;
  return s;
}

}  // namespace brt
