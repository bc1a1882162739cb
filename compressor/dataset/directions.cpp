#include "compressor/dataset/directions.h"

#include <fmt/format.h>

#include <cmath>

#include "core/math/constants.h"
#include "core/sphere/icosphere.h"
#include "core/util/error.h"

namespace brt {

Direction direction_from_degrees(double theta, double phi) {
  const double t = theta * kPi / 180, p = phi * kPi / 180;
  return {theta, phi, {std::sin(t) * std::cos(p), std::cos(t), std::sin(t) * std::sin(p)}};
}

namespace {

// The mirror image below the surface of out's directions, appended in the same order.
void add_mirror_image(std::vector<Direction>& out) {
  for (std::size_t i = 0, n = out.size(); i < n; ++i)
    out.push_back(direction_from_degrees(180 - out[i].theta_degrees, out[i].phi_degrees));
}

// "+horizon": rings at 80 and 88 degrees, 12 azimuths each, the second staggered by half a
// step, so that grazing light and views are sampled rather than continued from a ring at
// 72-75 degrees. Whole degrees, so that file names stay distinct.
void add_horizon_rings(std::vector<Direction>& out) {
  for (const int ring : {0, 1})
    for (int k = 0; k < 12; ++k) out.push_back(direction_from_degrees(ring ? 88 : 80, 30.0 * k + 15 * ring));
}

// spec without "+horizon"; name is the whole spec, for messages.
std::vector<Direction> base_direction_set(const std::string& spec, const std::string& name, const std::string& option,
                                          bool horizon) {
  std::vector<Direction> out;
  if (spec == "bonn81" || spec == "bonn162") {
    const int rings[6][2] = {{0, 1}, {15, 6}, {30, 12}, {45, 18}, {60, 20}, {75, 24}};
    for (const auto& ring : rings)
      for (int k = 0; k < ring[1]; ++k) out.push_back(direction_from_degrees(ring[0], 360.0 * k / ring[1]));
    if (horizon) add_horizon_rings(out);
    if (spec == "bonn162") add_mirror_image(out);
    return out;
  }
  const bool both = spec.rfind("icosa-both:", 0) == 0;
  if (both || spec.rfind("icosa:", 0) == 0) {
    const std::size_t prefix = both ? 11 : 6;
    int level = -1;
    try {
      std::size_t used = 0;
      level = std::stoi(spec.substr(prefix), &used);
      if (used != spec.size() - prefix) level = -1;
    } catch (const std::exception&) {
    }
    if (level < 0 || level > 5)
      throw Error(fmt::format("{} {}: expected {}N with N in 0..5", option, name, both ? "icosa-both:" : "icosa:"));
    for (const Vec3& v : icosphere_directions(level)) {
      const double theta = std::acos(std::max(-1.0, std::min(1.0, v.y))) * 180 / kPi;
      if (theta >= 89) continue;
      double phi = std::atan2(v.z, v.x) * 180 / kPi;
      if (phi < 0) phi += 360;
      out.push_back({theta, phi, normalized(v)});
    }
    if (horizon) add_horizon_rings(out);
    if (both) add_mirror_image(out);
    return out;
  }
  throw Error(fmt::format("{} {}: expected bonn81, bonn162, icosa:N or icosa-both:N, optionally followed by +horizon",
                          option, name));
}

}  // namespace

std::vector<Direction> direction_set(const std::string& spec, const std::string& option) {
  const std::string suffix = "+horizon";
  const bool horizon = spec.size() > suffix.size() && spec.compare(spec.size() - suffix.size(), suffix.size(), suffix) == 0;
  return base_direction_set(horizon ? spec.substr(0, spec.size() - suffix.size()) : spec, spec, option, horizon);
}

std::string angle_name(const Direction& d, char kind) {
  const long theta = std::lround(d.theta_degrees), phi = std::lround(d.phi_degrees) % 360;
  return fmt::format("t{}{:03d}_p{}{:03d}", kind, theta, kind, phi);
}

}  // namespace brt
