// brt-compress scene-facts SCENE --json: what a scene is, as data for whoever plans work
// on it (brt-report): every file it reads (the loader's list, with the key naming each),
// per object its size and whether it is a lone convex body's surface as built (after its
// transform and displacement), per material what the transfer and the renderer will do
// with it (a VOTF, grey light weights, light from below). The report plans from this and
// keeps no copy of scene knowledge of its own.
#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <iterator>

#include "compressor/commands.h"
#include "compressor/mesh/mesh_topology.h"
#include "core/meso/material_evaluation.h"
#include "core/meso/tile_geometry.h"
#include "core/scene/scene_description.h"
#include "core/util/error.h"

namespace brt {
namespace {

std::string type_of(const Material& m) {
  switch (m.kind) {
    case Material::Kind::emitter:
      return "emitter";
    case Material::Kind::plugin:
      return "plugin";
    case Material::Kind::bi_scale:
      return "bi_scale";
    case Material::Kind::surface:
      break;
  }
  switch (m.bsdf.type) {
    case Bsdf::Type::lambert:
      return "lambert";
    case Bsdf::Type::coated:
      return "coated";
    case Bsdf::Type::conductor:
      return "conductor";
  }
  return "surface";
}

// The triangles of the material's tile (null for measured data, which has none): with an
// object's uv_area what its explicit-geometry ground truth builds, for the report's plan.
nlohmann::json tile_triangles(const Material& m) {
  const TileSource& source = m.bi_scale.material->tile;
  if (source.kind == TileSource::Kind::measured) return nullptr;
  double tile_size[2] = {1, 1};
  return build_tile_mesh(source, std::filesystem::path(m.bi_scale.asset).parent_path().string(), tile_size)
      .triangle_count();
}

// The mesh's area in uv units (0 without uvs): a bi_scale object is covered by
// uv_area / tile_size^2 tiles.
double uv_area(const TriangleMesh& mesh) {
  if (mesh.uvs.empty()) return 0;
  double area = 0;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const float* a = &mesh.uvs[2 * mesh.indices[3 * t]];
    const float* b = &mesh.uvs[2 * mesh.indices[3 * t + 1]];
    const float* c = &mesh.uvs[2 * mesh.indices[3 * t + 2]];
    area += 0.5 * std::abs(double(b[0] - a[0]) * (c[1] - a[1]) - double(b[1] - a[1]) * (c[0] - a[0]));
  }
  return area;
}

nlohmann::json material_facts(const Material& m) {
  nlohmann::json out = {{"type", type_of(m)}};
  if (m.kind == Material::Kind::bi_scale) {
    const MaterialEvaluator evaluator(*m.bi_scale.material);
    out["asset"] = m.bi_scale.asset;
    out["tile_size"] = m.bi_scale.tile_size;
    out["votf"] = evaluator.has_votf();
    out["grey"] = evaluator.grey();
    out["light_basis"] = evaluator.light_basis_size();
    out["lit_from_below"] = evaluator.lit_from_below();
    out["seen_from_below"] = evaluator.seen_from_below();
    out["tile_triangles"] = tile_triangles(m);
  } else if (m.kind == Material::Kind::surface) {
    out["albedo"] = {m.bsdf.albedo.r, m.bsdf.albedo.g, m.bsdf.albedo.b};
    out["grey"] = m.bsdf.albedo.r == m.bsdf.albedo.g && m.bsdf.albedo.r == m.bsdf.albedo.b;
    out["emits"] = max_component(m.emission) > 0;
  }
  return out;
}

nlohmann::json rgb(Rgb c) { return {c.r, c.g, c.b}; }

// A material as the transfer sees it: everything that changes its light transport.
nlohmann::json material_description(const Material& m) {
  return {{"type", type_of(m)},
          {"albedo", rgb(m.bsdf.albedo)},
          {"specular", rgb(m.bsdf.specular)},
          {"roughness", m.bsdf.roughness},
          {"ior", m.bsdf.ior},
          {"emission", rgb(m.emission)},
          {"plugin", m.plugin},
          {"parameters", m.parameters_json},
          {"asset", m.bi_scale.asset},
          {"tile_size", m.bi_scale.tile_size}};
}

// What `brt-compress transfer` reads of a scene: its objects and their materials, and the
// files they name, but neither the camera, the environment, the lights nor the
// integrator, so that a step keyed on this is not rerun when only those change (relighting
// and new views need no new precompute).
nlohmann::json transfer_reads(const SceneDescription& d) {
  nlohmann::json objects = nlohmann::json::array(), materials = nlohmann::json::object();
  for (const ObjectDescription& o : d.objects) {
    std::vector<double> transform;
    for (const auto& row : o.transform.m) transform.insert(transform.end(), std::begin(row), std::end(row));
    transform.insert(transform.end(), {o.transform.t.x, o.transform.t.y, o.transform.t.z});
    nlohmann::json object = {{"name", o.name},
                             {"mesh", o.mesh},
                             {"smooth_normals", o.smooth_normals},
                             {"transform", transform},
                             {"material", o.material}};
    if (o.displacement)
      object["displacement"] = {{"height", o.displacement->height},
                                {"scale", o.displacement->scale},
                                {"subdivisions", o.displacement->subdivisions}};
    if (o.meso) object["meso"] = {{"tile", o.meso->tile}, {"grid", o.meso->grid}, {"repeat", {o.meso->nx, o.meso->nz}}};
    objects.push_back(object);
  }
  for (const Material& m : d.materials) materials[m.name] = material_description(m);
  nlohmann::json inputs = nlohmann::json::array();
  for (const SceneInput& i : d.inputs)
    if (i.path != d.file && i.path != d.environment_map) inputs.push_back(i.path);
  return {{"inputs", inputs}, {"description", {{"objects", objects}, {"materials", materials}}}};
}

nlohmann::json scene_facts(const SceneDescription& description, const Scene& scene) {
  nlohmann::json inputs = nlohmann::json::array();
  for (const SceneInput& i : scene.inputs) inputs.push_back({{"path", i.path}, {"key", i.key}});
  nlohmann::json objects = nlohmann::json::array();
  for (const SceneObject& o : scene.objects)
    objects.push_back({{"name", o.name},
                       {"kind", o.is_instanced() ? "meso" : "mesh"},
                       {"vertices", o.mesh.vertex_count()},
                       {"triangles", o.mesh.triangle_count()},
                       {"uv_area", uv_area(o.mesh)},
                       // one material, or (OBJ with MTL materials) one per triangle: null
                       {"material", o.triangle_materials.empty() ? nlohmann::json(scene.materials[o.material].name)
                                                                 : nlohmann::json()},
                       {"closed_convex", !o.is_instanced() && is_closed_convex(o.mesh)}});
  nlohmann::json materials = nlohmann::json::object();
  for (const Material& m : scene.materials) materials[m.name] = material_facts(m);
  const Environment& e = scene.environment;
  return {{"scene", scene.file},
          {"inputs", inputs},
          {"camera", {{"resolution", {scene.camera.width, scene.camera.height}}}},
          {"environment", {{"map", e.map_path.empty() ? nlohmann::json() : nlohmann::json(e.map_path)}}},
          {"integrator", {{"max_depth", scene.integrator.max_depth}}},
          {"objects", objects},
          {"materials", materials},
          {"brt", {{"transfer", scene.brt_transfer}, {"lighting", scene.brt_lighting}}},
          {"transfer", transfer_reads(description)}};
}

void print_summary(const nlohmann::json& f) {
  fmt::print("scene: {}\nreads {} files:\n", f["scene"].get<std::string>(), f["inputs"].size());
  for (const auto& i : f["inputs"])
    fmt::print("  {}{}\n", i["path"].get<std::string>(),
               i["key"].get<std::string>().empty() ? "" : " (" + i["key"].get<std::string>() + ")");
  for (const auto& o : f["objects"])
    fmt::print("object '{}': {} vertices, {} triangles{}\n", o["name"].get<std::string>(), o["vertices"].get<int>(),
               o["triangles"].get<int>(), o["closed_convex"].get<bool>() ? ", closed and convex" : "");
}

}  // namespace

Command add_scene_facts_command(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand(
      "scene-facts", "what a scene is: the files it reads, its objects and materials (--json: as JSON on stdout)");
  auto path = std::make_shared<std::string>();
  auto as = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  app->add_option("SCENE", *path, "scene file, or - to read the scene from stdin (with --as)")->required();
  app->add_option("--as", *as,
                  "with -: the path the scene on stdin will have (its folder resolves relative paths; messages name "
                  "it): facts of a scene not written yet");
  app->add_flag("--json", *json, "print the facts as one JSON object (the format brt-report reads)");
  return {app, [path, as, json] {
            if ((*path == "-") != !as->empty()) throw Error("--as goes with SCENE - (a scene read from stdin)");
            SceneDescription description;
            if (*path == "-") {
              const std::string text((std::istreambuf_iterator<char>(std::cin)), std::istreambuf_iterator<char>());
              const std::string folder = std::filesystem::path(*as).parent_path().string();
              description = describe_scene_text(text, *as, folder.empty() ? "." : folder);
            } else {
              description = describe_scene(*path);
            }
            const nlohmann::json facts = scene_facts(description, build_scene(description));
            if (*json)
              fmt::print("{}\n", facts.dump(1));
            else
              print_summary(facts);
          }};
}

}  // namespace brt
