// brt-compress meso: simulate a meso-structure tile into a BTF + VOTF dataset.
#include <fmt/format.h>

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>

#include "compressor/commands.h"
#include "compressor/meso/simulate.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/finite_options.h"

namespace brt {
namespace {

struct MesoArgs {
  std::string source, procedural, grid, output, lights = "bonn81", views = "bonn81";
  std::vector<std::string> params;
  double height_scale = 0.1, voxel = 1.0 / 128;
  std::vector<double> tile_size;
  int resolution = 64, spp = 16, bounces = 3;
  std::uint64_t seed = 1;
  Reflectance reflectance;
  std::vector<double> tint;
};

std::map<std::string, double> parse_params(const std::vector<std::string>& params) {
  std::map<std::string, double> out;
  for (const std::string& p : params) {
    const std::size_t eq = p.find('=');
    double value = 0;
    std::size_t used = 0;
    try {
      if (eq != std::string::npos) value = std::stod(p.substr(eq + 1), &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (eq == std::string::npos || eq == 0 || used != p.size() - eq - 1)
      throw Error("--param " + p + ": expected NAME=NUMBER");
    out[p.substr(0, eq)] = value;
  }
  return out;
}

TileSource tile_source(const MesoArgs& a) {
  if (a.procedural.empty() == a.source.empty())
    throw Error("give exactly one of SOURCE (.vdb level set or height-field image) and --procedural NAME");
  TileSource s;
  if (!a.procedural.empty()) {
    s.kind = TileSource::Kind::procedural;
    s.name = a.procedural;
    s.parameters = procedural_parameters(a.procedural, parse_params(a.params));
    s.voxel = a.voxel;
    return s;
  }
  if (!a.params.empty()) throw Error("--param only applies to --procedural generators");
  s.path = a.source;
  if (std::filesystem::path(a.source).extension() == ".vdb") {
    s.kind = TileSource::Kind::level_set;
    s.grid = a.grid;
  } else {
    if (!a.grid.empty()) throw Error("--grid only applies to .vdb sources");
    s.kind = TileSource::Kind::height_field;
    s.height_scale = a.height_scale;
  }
  return s;
}

MesoTile make_tile(const MesoArgs& a) {
  MesoTile tile;
  tile.source = tile_source(a);
  tile.mesh = build_tile_mesh(tile.source, "", tile.tile_size);
  record_geometry(tile.source, tile.mesh);
  if (a.tile_size.size() == 2) {
    // The simulated cell is a unit square in tile units: its world size has one scale.
    if (!(a.tile_size[0] > 0 && std::isfinite(a.tile_size[0]) && a.tile_size[0] == a.tile_size[1]))
      throw Error(
          fmt::format("--tile-size {} {}: expected two equal positive finite numbers (the simulated tile is "
                      "square)",
                      a.tile_size[0], a.tile_size[1]));
    tile.tile_size[0] = a.tile_size[0];
    tile.tile_size[1] = a.tile_size[1];
  }
  tile.source.reflectance = a.reflectance;
  if (a.tint.size() == 3) tile.source.reflectance.tint = {a.tint[0], a.tint[1], a.tint[2]};
  tile.bsdf = make_bsdf(tile.source.reflectance);
  return tile;
}

std::string describe(const TileSource& s) {
  if (s.kind == TileSource::Kind::procedural) return fmt::format("procedural {} (voxel 1/{:g})", s.name, 1 / s.voxel);
  return s.path;
}

void run_meso(const MesoArgs& a) {
  check_dataset_destination(a.output);
  if (!a.source.empty()) check_output_paths({a.source}, {a.output});
  SimulationOptions o;
  o.lights = direction_set(a.lights, "--lights");
  o.views = direction_set(a.views, "--views");
  o.resolution = a.resolution;
  o.spp = a.spp;
  o.bounces = a.bounces;
  o.seed = a.seed;
  const MesoTile tile = make_tile(a);
  fmt::print("tile: {} ({} triangles), {} lights x {} views, {}x{} texels, {} spp, {} bounces\n", describe(tile.source),
             tile.mesh.triangle_count(), o.lights.size(), o.views.size(), o.resolution, o.resolution, o.spp, o.bounces);
  std::fflush(stdout);  // what is being done, before the minutes it may take
  const auto start = std::chrono::steady_clock::now();
  MesoDataset d = simulate(tile, o);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  d.generation = {{"lights", a.lights},
                  {"views", a.views},
                  {"resolution", std::to_string(a.resolution)},
                  {"spp", std::to_string(a.spp)},
                  {"bounces", std::to_string(a.bounces)},
                  {"seed", std::to_string(a.seed)}};
  d.tile = tile.source;
  if (!d.tile.path.empty()) d.tile.path = rebase_tile_path(d.tile.path, "", a.output);
  write_dataset(d, a.output);
  fmt::print("simulated in {:.2f}s; wrote {} ({} images, VOTF for {} views)\n", seconds, a.output, d.btf.size(),
             d.votf.size());
}

}  // namespace

Command add_meso_command(CLI::App& parent) {
  CLI::App* app =
      parent.add_subcommand("meso", "simulate a periodic meso-structure tile into a BTF + VOTF dataset (Embree)");
  auto a = std::make_shared<MesoArgs>();
  app->add_option("SOURCE", a->source, "OpenVDB level set (.vdb) or height field (EXR, PNG)");
  app->add_option("--procedural", a->procedural, "built-in tile: sponge, fiber, wool or roughhole")
      ->check(CLI::IsMember({"sponge", "fiber", "wool", "roughhole"}));
  app->add_option("--param", a->params, "generator parameter NAME=VALUE (repeatable; see README)");
  app->add_option("--grid", a->grid, ".vdb: grid name (default: the first float grid)");
  app->add_option("--voxel", a->voxel, "procedural: meshing resolution in tile units (ground truth uses the same)")
      ->check(CLI::Range(1.0 / 1024, 0.25))
      ->capture_default_str();
  app->add_option("--height-scale", a->height_scale, "height field: tile units per unit of luminance")
      ->capture_default_str();
  app->add_option("--tile-size", a->tile_size,
                  "tile size in world units along x and z (default: 1 1, or the level set's extent)")
      ->expected(2);
  app->add_option("-o,--output", a->output, "dataset folder to create")->required();
  app->add_option("--lights", a->lights,
                  "light directions: bonn81, bonn162 (bonn81 and its mirror image below the surface), icosa:N or icosa-both:N (its mirror image too); +horizon adds rings at 80 and 88 degrees")
      ->capture_default_str();
  app->add_option("--views", a->views,
                  "view directions: as --lights")
      ->capture_default_str();
  app->add_option("--res", a->resolution, "texels along each side")->check(CLI::Range(1, 4096))->capture_default_str();
  app->add_option("--spp", a->spp, "rays per texel")->check(CLI::Range(1, 1 << 20))->capture_default_str();
  app->add_option("--bounces", a->bounces, "indirect bounces inside the structure")
      ->check(CLI::Range(0, 64))
      ->capture_default_str();
  app->add_option("--seed", a->seed, "seed of the random streams")->check(kWholeNumber)->capture_default_str();
  app->add_option("--albedo", a->reflectance.albedo, "Lambert albedo")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app->add_option("--tint", a->tint, "RGB tint multiplying the albedo")->expected(3)->check(CLI::Range(0.0, 1.0));
  app->add_option("--specular", a->reflectance.specular,
                  "normal-incidence reflectance of a rough specular coat (0: none)")
      ->check(CLI::Range(0.0, 0.99))
      ->capture_default_str();
  app->add_option("--roughness", a->reflectance.roughness, "GGX alpha of the coat")
      ->check(CLI::Range(1e-3, 1.0))
      ->capture_default_str();
  return {app, [a] { run_meso(*a); }};
}

}  // namespace brt
