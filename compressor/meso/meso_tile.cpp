#include "compressor/meso/meso_tile.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/geometry/displacement.h"
#include "core/geometry/vdb_mesh.h"
#include "core/image/image_io.h"
#include "core/math/constants.h"
#include "core/trace/sampler.h"
#include "core/util/error.h"

namespace brt {
namespace {

// Periodic difference in [-0.5, 0.5).
double wrap(double d) { return d - std::floor(d + 0.5); }

// A smooth periodic noise in x and z (period 1), of unit-ish amplitude: a sum of waves
// with integer frequencies and seeded phases.
double periodic_noise(Vec3 p, std::uint64_t seed, int octaves) {
  double sum = 0, amplitude = 1, norm = 0;
  for (int o = 0; o < octaves; ++o) {
    for (int w = 0; w < 4; ++w) {
      Sampler s(seed, static_cast<std::uint64_t>(o), static_cast<std::uint64_t>(w));
      const int f = 2 << o;
      const double fx = std::floor(s.next() * (2 * f + 1)) - f, fz = std::floor(s.next() * (2 * f + 1)) - f;
      const double fy = (s.next() * 2 - 1) * f, phase = kTwoPi * s.next();
      sum += amplitude * std::sin(kTwoPi * (fx * p.x + fy * p.y + fz * p.z) + phase);
      norm += amplitude;
    }
    amplitude *= 0.5;
  }
  return sum / std::sqrt(norm);
}

double slab(Vec3 p, double lo, double hi) { return std::max(lo - p.y, p.y - hi); }

double sponge(Vec3 p, const std::map<std::string, double>& k) {
  const double n = periodic_noise(p, static_cast<std::uint64_t>(k.at("seed")), 3);
  return std::max(k.at("porosity") - n, slab(p, 0, k.at("height")));
}

// Warp threads along x and weft threads along z, passing over and under each other.
double fiber(Vec3 p, const std::map<std::string, double>& k) {
  const double r = k.at("radius"), a = k.at("amplitude"), c = a + r;
  double d = 1e9;
  for (double z0 : {0.25, 0.75}) {
    const double sign = z0 < 0.5 ? 1 : -1;
    const double yc = c + sign * a * std::sin(kTwoPi * p.x);
    d = std::min(d, std::hypot(wrap(p.z - z0), p.y - yc) - r);
  }
  for (double x0 : {0.25, 0.75}) {
    const double sign = x0 < 0.5 ? -1 : 1;
    const double yc = c + sign * a * std::sin(kTwoPi * p.z);
    d = std::min(d, std::hypot(wrap(p.x - x0), p.y - yc) - r);
  }
  return d;
}

// Yarns of three strands twisted about their axis; the yarn along z loops over and under
// the yarn along x.
double wool(Vec3 p, const std::map<std::string, double>& k) {
  const double strand = k.at("strand_radius"), ply = k.at("ply_radius"), twist = std::round(k.at("twist"));
  const double loop = k.at("loop_height"), c = ply + strand + loop;
  double d = 1e9;
  for (int strand_index = 0; strand_index < 3; ++strand_index) {
    const double turn = kTwoPi * (twist * p.x + strand_index / 3.0);
    const double y_axis = c - loop * std::cos(kTwoPi * p.x * 2);
    d = std::min(d, std::hypot(wrap(p.z - 0.5 - ply * std::sin(turn)), p.y - y_axis - ply * std::cos(turn)) - strand);
    const double turn_z = kTwoPi * (twist * p.z + strand_index / 3.0);
    const double y_axis_z = c + loop * std::cos(kTwoPi * p.z * 2);
    d = std::min(
        d, std::hypot(wrap(p.x - 0.5 - ply * std::sin(turn_z)), p.y - y_axis_z - ply * std::cos(turn_z)) - strand);
  }
  return d;
}

// A plate with rough faces and a round through-hole at the tile centre.
double roughhole(Vec3 p, const std::map<std::string, double>& k) {
  const double t = k.at("thickness"), rough = k.at("roughness") * periodic_noise(p, 7, 3);
  const double plate = std::fabs(p.y - 0.5 * t - 0.05) - 0.5 * t - rough;
  const double hole = k.at("radius") - std::hypot(wrap(p.x - 0.5), wrap(p.z - 0.5));
  return std::max(plate, hole);
}

}  // namespace

Bsdf make_bsdf(const Reflectance& r) {
  Bsdf b;
  b.albedo = r.albedo * r.tint;
  if (r.specular > 0) {
    b.type = Bsdf::Type::coated;
    b.roughness = r.roughness;
    const double s = std::sqrt(std::min(r.specular, 0.99));
    b.ior = (1 + s) / (1 - s);  // the index whose normal-incidence Fresnel is `specular`
  }
  return b;
}

std::map<std::string, double> procedural_defaults(const std::string& name) {
  if (name == "sponge") return {{"porosity", 0.1}, {"height", 0.5}, {"seed", 1}};
  if (name == "fiber") return {{"radius", 0.11}, {"amplitude", 0.07}};
  if (name == "wool") return {{"strand_radius", 0.045}, {"ply_radius", 0.06}, {"twist", 2}, {"loop_height", 0.06}};
  if (name == "roughhole") return {{"radius", 0.25}, {"thickness", 0.1}, {"roughness", 0.01}};
  throw Error("--procedural " + name + ": expected sponge, fiber, wool or roughhole");
}

TriangleMesh procedural_tile(const std::string& name, const std::map<std::string, double>& parameters, double voxel) {
  std::map<std::string, double> k = procedural_defaults(name);
  for (const auto& [key, value] : parameters) {
    if (!k.count(key)) {
      std::string known;
      for (const auto& kv : k) known += (known.empty() ? "" : ", ") + kv.first;
      throw Error(fmt::format("--param {}: '{}' takes {}", key, name, known));
    }
    k[key] = value;
  }
  double (*f)(Vec3, const std::map<std::string, double>&) = name == "sponge"  ? sponge
                                                            : name == "fiber" ? fiber
                                                            : name == "wool"  ? wool
                                                                              : roughhole;
  // A margin of two voxels beyond the cell: the mesh then holds every surface inside it.
  const double m = 2 * voxel;
  TriangleMesh mesh = mesh_implicit([&](Vec3 p) { return f(p, k); }, {-m, -0.1, -m}, {1 + m, 1.2, 1 + m}, voxel);
  if (mesh.triangle_count() == 0) throw Error("--procedural " + name + ": these parameters give an empty surface");
  return mesh;
}

TriangleMesh level_set_tile(const std::string& path, const std::string& grid, double tile_size[2]) {
  TriangleMesh mesh = mesh_level_set(path, grid);
  const Bounds b = bounds_of(mesh);
  const double sx = b.extent().x, sz = b.extent().z;
  if (sx <= 0 || sz <= 0) throw Error(path + ": the level set has no extent in x or z");
  // The periodic tracer and the texel grid assume a square cell.
  if (std::abs(sx - sz) > 1e-6 * std::max(sx, sz))
    throw Error(fmt::format("{}: the level set's x-z extent is {:g} x {:g}: expected a square tile (equal extents)",
                            path, sx, sz));
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    mesh.positions[3 * v] = static_cast<float>((mesh.positions[3 * v] - b.lo.x) / sx);
    mesh.positions[3 * v + 1] = static_cast<float>((mesh.positions[3 * v + 1] - b.lo.y) / sx);
    mesh.positions[3 * v + 2] = static_cast<float>((mesh.positions[3 * v + 2] - b.lo.z) / sx);
  }
  compute_vertex_normals(mesh);
  tile_size[0] = sx;
  tile_size[1] = sz;
  return mesh;
}

TriangleMesh height_field_tile(const std::string& path, double scale) {
  const Image height = read_image(path);
  const int w = height.width, h = height.height;
  TriangleMesh mesh;
  for (int j = 0; j <= h; ++j)
    for (int i = 0; i <= w; ++i) {
      const double u = static_cast<double>(i) / w, v = static_cast<double>(j) / h;
      mesh.positions.insert(
          mesh.positions.end(),
          {static_cast<float>(u), static_cast<float>(scale * sample_height(height, u, v)), static_cast<float>(v)});
    }
  auto id = [&](int i, int j) { return static_cast<std::uint32_t>(j * (w + 1) + i); };
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i)  // counter-clockwise seen from +y
      mesh.indices.insert(mesh.indices.end(),
                          {id(i, j), id(i, j + 1), id(i + 1, j + 1), id(i, j), id(i + 1, j + 1), id(i + 1, j)});
  compute_vertex_normals(mesh);
  return mesh;
}

}  // namespace brt
