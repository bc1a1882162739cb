#include "core/meso/tile_geometry.h"

#include <fmt/format.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/geometry/vdb_mesh.h"
#include "core/image/image_io.h"
#include "core/math/constants.h"
#include "core/trace/sampler.h"
#include "core/util/crc.h"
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

std::map<std::string, double> procedural_parameters(const std::string& name,
                                                    const std::map<std::string, double>& parameters) {
  std::map<std::string, double> k = procedural_defaults(name);
  for (const auto& [key, value] : parameters) {
    if (!k.count(key)) {
      std::string known;
      for (const auto& kv : k) known += (known.empty() ? "" : ", ") + kv.first;
      throw Error(fmt::format("--param {}: '{}' takes {}", key, name, known));
    }
    if (!std::isfinite(value)) throw Error(fmt::format("--param {}: expected a finite number", key));
    k[key] = value;
  }
  return k;
}

TriangleMesh procedural_tile(const std::string& name, const std::map<std::string, double>& parameters, double voxel) {
  const std::map<std::string, double> k = procedural_parameters(name, parameters);
  if (!(voxel >= 1.0 / 1024 && voxel <= 0.25))
    throw Error(fmt::format("--voxel {:g}: expected a meshing resolution in [1/1024, 1/4] tile units", voxel));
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
  // Vertices at texel centres, one ring beyond the cell on every side (wrapped), so the
  // triangles cover the whole cell [0, 1)^2 and the geometry is periodic.
  for (int j = -1; j <= h; ++j)
    for (int i = -1; i <= w; ++i) {
      const Rgb texel = height.at((i + w) % w, (j + h) % h);
      mesh.positions.insert(mesh.positions.end(),
                            {static_cast<float>((i + 0.5) / w), static_cast<float>(scale * luminance(texel)),
                             static_cast<float>((j + 0.5) / h)});
    }
  auto id = [&](int i, int j) { return static_cast<std::uint32_t>((j + 1) * (w + 2) + i + 1); };
  for (int j = -1; j < h; ++j)
    for (int i = -1; i < w; ++i)  // counter-clockwise seen from +y
      mesh.indices.insert(mesh.indices.end(),
                          {id(i, j), id(i, j + 1), id(i + 1, j + 1), id(i, j), id(i + 1, j + 1), id(i + 1, j)});
  compute_vertex_normals(mesh);
  return mesh;
}

TriangleMesh build_tile_mesh(const TileSource& source, const std::string& base_dir, double tile_size[2]) {
  const std::filesystem::path p(source.path);
  const std::string file =
      p.is_absolute() || base_dir.empty() ? p.string() : (std::filesystem::path(base_dir) / p).string();
  switch (source.kind) {
    case TileSource::Kind::procedural:
      return procedural_tile(source.name, source.parameters, source.voxel);
    case TileSource::Kind::level_set:
      return level_set_tile(file, source.grid, tile_size);
    case TileSource::Kind::height_field:
      return height_field_tile(file, source.height_scale);
    case TileSource::Kind::measured:
      break;
  }
  throw Error("the material comes from measured (imported) data: it has no tile geometry to rebuild");
}

std::string rebase_tile_path(const std::string& path, const std::string& from_dir, const std::string& to_dir) {
  namespace fs = std::filesystem;
  const fs::path p(path);
  if (p.is_absolute()) return path;
  const fs::path absolute = fs::absolute(from_dir.empty() ? p : fs::path(from_dir) / p).lexically_normal();
  return absolute.lexically_relative(fs::absolute(to_dir.empty() ? fs::path(".") : fs::path(to_dir)).lexically_normal())
      .string();
}

std::uint32_t mesh_crc(const TriangleMesh& mesh) {
  return mesh_arrays_crc32(mesh.positions.data(), mesh.positions.size(), mesh.indices.data(), mesh.indices.size());
}

void record_geometry(TileSource& source, const TriangleMesh& mesh) {
  const Bounds b = bounds_of(mesh);
  source.shell_bottom = b.lo.y;
  source.shell_top = b.hi.y;
  source.mesh_crc = mesh_crc(mesh);
}

}  // namespace brt
