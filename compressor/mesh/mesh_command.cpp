// brt-compress mesh: a macro mesh ready for bi-scale materials: Loop subdivision, an
// automatic atlas (or the mesh's own uvs) with world-length uvs, smooth normals, written
// as OBJ with its parametrisation report.
#include <fmt/format.h>

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "compressor/commands.h"
#include "compressor/facts/output_facts.h"
#include "compressor/mesh/atlas.h"
#include "compressor/mesh/atlas_quality.h"
#include "compressor/mesh/mesh_topology.h"
#include "compressor/mesh/subdivide.h"
#include "core/asset/asset_file.h"
#include "core/geometry/mesh_io.h"
#include "core/geometry/obj_writer.h"
#include "core/geometry/procedural_meshes.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/memory_budget.h"

namespace brt {
namespace {

struct MeshArgs {
  std::string input, output, procedural, charts;
  std::vector<std::string> regions;  // --regions AXIS VALUE BELOW ABOVE
  int subdivide = 0, plane_quads = 16, uv_set = 0;
  double max_chart_angle = 40, plane_size = 10, plane_fine = 0;
};

// Area-weighted normals of the welded surface, shared by every copy of a seam vertex.
void smooth_normals(TriangleMesh& mesh, const std::vector<std::uint32_t>& welded_of) {
  TriangleMesh welded = welded_surface(mesh, welded_of);
  compute_vertex_normals(welded);
  mesh.normals.resize(mesh.positions.size());
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
    std::copy(&welded.normals[3 * welded_of[v]], &welded.normals[3 * welded_of[v] + 3], &mesh.normals[3 * v]);
}

struct Prepared {
  TriangleMesh mesh;
  std::vector<std::uint32_t> welded_of;
  std::size_t degenerate = 0;
};

// --charts keep: the mesh's uvs (face-varying through subdivision), untouched at level 0.
Prepared keep_uvs(const TriangleMesh& in, int levels, const std::string& source) {
  if (in.uvs.empty()) throw Error(source + ": --charts keep needs a mesh with uvs (vt); --charts auto makes them");
  Prepared p;
  if (levels == 0) {
    p.mesh = in;
    weld_positions(in, p.welded_of);
    if (p.mesh.normals.empty()) smooth_normals(p.mesh, p.welded_of);
    return p;
  }
  SubdivisionInput s;
  std::vector<std::uint32_t> welded_of;
  s.mesh = weld_positions(in, welded_of);
  s.uvs = in.uvs;
  s.uv_index = in.indices;
  p.mesh = loop_subdivide(s, levels, source);
  weld_positions(p.mesh, p.welded_of);
  smooth_normals(p.mesh, p.welded_of);
  return p;
}

// --charts auto: welded, checked, subdivided, then charted and flattened.
Prepared auto_charts(const TriangleMesh& in, int levels, double max_angle, const std::string& source,
                     std::size_t& charts) {
  Prepared p;
  std::vector<std::uint32_t> welded_of;
  TriangleMesh welded = weld_positions(in, welded_of);
  p.degenerate = remove_degenerate_triangles(welded);
  check_manifold(welded, source);
  if (levels > 0) welded = loop_subdivide({welded, {}, {}}, levels, source);
  compute_vertex_normals(welded);
  Atlas atlas = build_atlas(welded, max_angle);
  charts = atlas.charts;
  p.mesh = std::move(atlas.mesh);
  p.welded_of = std::move(atlas.welded_of);
  return p;
}

// Each level of Loop subdivision makes four triangles of one; the subdivision tables, the
// atlas and the written mesh hold about 700 bytes per triangle of the result (measured:
// 607 MB for the bunny at level 4, 0.94 M triangles; 990 MB for a plane of 1024^2 quads).
void check_mesh_memory(double triangles, int levels, const std::string& source) {
  const double result = triangles * std::pow(4.0, levels);
  check_memory(700 * result,
               fmt::format("{} ({:.3g} triangles after {} levels of subdivision)", source, result, levels));
}

// The mesh to prepare, and its MTL materials (which name its material regions) if it has any.
TriangleMesh input_mesh(const MeshArgs& a, std::string& source, std::vector<MtlMaterial>& mtl) {
  if (a.input.empty() == a.procedural.empty()) throw Error(fmt::format("give exactly one of IN ({}) and --procedural", mesh_extensions()));
  if (a.procedural == "cloth") {
    // One chart: the sheet flattened conformally (its uvs from the undraped sheet stretch
    // where the drape is not isometric).
    source = "procedural cloth";
    TriangleMesh cloth = draped_cloth(234);
    std::vector<std::uint32_t> all(cloth.triangle_count());
    std::iota(all.begin(), all.end(), 0u);
    std::vector<double> uv(2 * cloth.vertex_count());
    if (!lscm(cloth, all, uv)) throw Error("procedural cloth: its conformal map flipped a triangle");
    cloth.uvs.assign(uv.begin(), uv.end());
    return cloth;
  }
  if (a.procedural == "plane") {
    source = fmt::format("procedural plane {:g} x {:g}", a.plane_size, a.plane_size);
    check_mesh_memory(2.0 * a.plane_quads * a.plane_quads, a.subdivide, source);  // before it is made
    if (a.plane_fine == 0) return ground_plane(a.plane_size, a.plane_quads);
    if (a.plane_fine >= a.plane_size)
      throw Error(fmt::format("--fine {:g}: expected less than --size {:g}", a.plane_fine, a.plane_size));
    source += fmt::format(", graded from {} quads across the central {:g}", a.plane_quads, a.plane_fine);
    return graded_ground_plane(a.plane_size, a.plane_fine, a.plane_quads);
  }
  check_input_file(a.input);
  source = a.input;
  LoadedMesh loaded = load_mesh(a.input, a.uv_set);
  check_mesh(loaded.mesh, a.input);
  mtl = std::move(loaded.mtl);
  return std::move(loaded.mesh);
}

// --regions AXIS VALUE BELOW ABOVE: two material regions of the input mesh, split by the
// plane where the coordinate AXIS (of the file, before any transform) is VALUE, each
// triangle by its centroid; they replace any MTL materials the mesh had.
void plane_regions(const std::vector<std::string>& r, TriangleMesh& mesh, std::vector<MtlMaterial>& mtl) {
  const std::string axes = "xyz";
  if (r[0].size() != 1 || axes.find(r[0]) == std::string::npos)
    throw Error("--regions " + r[0] + ": expected the axis x, y or z first");
  char* end = nullptr;
  const double value = std::strtod(r[1].c_str(), &end);
  if (end == r[1].c_str() || *end != '\0' || !std::isfinite(value))
    throw Error("--regions: '" + r[1] + "' is not a finite coordinate (expected AXIS VALUE BELOW ABOVE)");
  if (r[2].empty() || r[2] == r[3] || r[2].find_first_of(" \t") != std::string::npos ||
      r[3].find_first_of(" \t") != std::string::npos)
    throw Error("--regions: expected two different region names without spaces, got '" + r[2] + "' and '" + r[3] + "'");
  const std::size_t axis = axes.find(r[0]);
  mesh.material_names = {r[2], r[3]};
  mtl = {{r[2], {0.8, 0.8, 0.8}, {}}, {r[3], {0.8, 0.8, 0.8}, {}}};
  mesh.triangle_materials.assign(mesh.triangle_count(), 0);
  std::size_t above = 0;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    double sum = 0;
    for (int k = 0; k < 3; ++k) sum += mesh.positions[3 * mesh.indices[3 * t + k] + axis];
    if (sum / 3 >= value) mesh.triangle_materials[t] = 1, ++above;
  }
  if (above == 0 || above == mesh.triangle_count())
    throw Error(fmt::format("--regions {} {}: every triangle lies on one side ({} of {} at or above): expected two "
                            "regions",
                            r[0], r[1], above, mesh.triangle_count()));
}

// A surface to parametrise: at least one triangle with a positive area.
void check_surface(const TriangleMesh& mesh, const std::string& source) {
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const std::uint32_t* i = &mesh.indices[3 * t];
    if (length(cross(mesh.position(i[1]) - mesh.position(i[0]), mesh.position(i[2]) - mesh.position(i[0]))) > 0) return;
  }
  throw Error(
      fmt::format("{}: all {} triangles are degenerate (zero area: repeated or collinear corners); there is "
                  "no surface to parametrise",
                  source, mesh.triangle_count()));
}

void run_mesh(const MeshArgs& a, const Invocation& invocation) {
  if (std::filesystem::path(a.output).extension() != ".obj")
    throw Error(a.output + ": --output must be an .obj file (the mesh is written as Wavefront OBJ)");
  // An input with MTL materials keeps them as material regions (usemtl groups) in the
  // output, with its own MTL library beside it (the scene's `regions` name them).
  // Its input's MTL libraries are inputs too: OUT.mtl must not overwrite one.
  const std::string mtl_path = std::filesystem::path(a.output).replace_extension(".mtl").string();
  std::vector<std::string> inputs;
  if (!a.input.empty()) {
    inputs = obj_material_libraries(a.input);
    if (std::filesystem::path(a.input).extension() == ".gltf") inputs = gltf_buffer_files(a.input);
    inputs.push_back(a.input);
  }
  check_output_paths(inputs, {a.output, sidecar_path(a.output), mtl_path});
  std::string source;
  const auto start = std::chrono::steady_clock::now();
  std::vector<MtlMaterial> mtl;
  TriangleMesh in = input_mesh(a, source, mtl);
  if (!a.regions.empty()) plane_regions(a.regions, in, mtl);
  check_surface(in, source);
  check_mesh_memory(double(in.triangle_count()), a.subdivide, source);
  const std::string charts = a.charts.empty() ? (in.uvs.empty() ? "auto" : "keep") : a.charts;
  std::size_t chart_count = 0;
  Prepared p = charts == "keep" ? keep_uvs(in, a.subdivide, source)
                                : auto_charts(in, a.subdivide, a.max_chart_angle, source, chart_count);
  const AtlasQuality q = measure_atlas(p.mesh, p.welded_of);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::vector<std::string> report = {
      fmt::format("{}: {} vertices, {} triangles after {} levels of Loop subdivision", source, p.mesh.vertex_count(),
                  p.mesh.triangle_count(), a.subdivide),
      fmt::format(
          "uvs: {} ({} charts), seams {:.2f} % of the edge length, uv per world length {:.4g}",
          charts == "keep" ? "kept" : fmt::format("automatic atlas, charts within {:g} degrees", a.max_chart_angle),
          q.charts, 100 * q.seam_fraction, q.uv_per_world),
      fmt::format("stretch (sigma_max / sigma_min, area-weighted): mean {:.4f}, 95th percentile {:.4f}; flipped "
                  "triangles {}",
                  q.stretch_mean, q.stretch_p95, q.flipped),
      fmt::format("uv scale (uv length per world length, area-weighted): 5th percentile {:.4f}, 95th {:.4f}",
                  q.scale_p05, q.scale_p95)};
  if (p.degenerate > 0) report.push_back(fmt::format("removed {} degenerate (zero-area) triangles", p.degenerate));
  for (const std::string& line : report) fmt::print("{}\n", line);
  std::vector<std::string> comments = {
      std::string("brt-compress ") + BRT_VERSION + " mesh",
      "command: " + make_provenance(invocation.argc, invocation.argv, {}).command_line};
  comments.insert(comments.end(), report.begin(), report.end());
  comments.push_back("uvs are world lengths (tile coordinates = uv / tile_size); tangent frames follow from the uvs");
  check_mesh(p.mesh, source + " (the result)");  // every value finite and within range before it is written
  const nlohmann::json facts = {{"source", source},
                                {"vertices", p.mesh.vertex_count()},
                                {"triangles", p.mesh.triangle_count()},
                                {"levels", a.subdivide},
                                {"charts", {{"kind", charts}, {"count", q.charts}, {"max_angle", a.max_chart_angle}}},
                                {"seam_fraction", q.seam_fraction},
                                {"uv_per_world", q.uv_per_world},
                                {"stretch", {{"mean", q.stretch_mean}, {"p95", q.stretch_p95}}},
                                {"flipped", q.flipped},
                                {"uv_scale", {{"p05", q.scale_p05}, {"p95", q.scale_p95}}},
                                {"degenerate_removed", p.degenerate},
                                {"materials", p.mesh.material_names},
                                {"seconds", seconds}};
  OutputGroup files;  // the mesh and its sidecar together
  if (!mtl.empty()) {
    write_mtl(mtl, files.add(mtl_path));
    write_obj(p.mesh, files.add(a.output), comments, std::filesystem::path(mtl_path).filename().string());
  } else {
    write_obj(p.mesh, files.add(a.output), comments);
  }
  write_sidecar(files, a.output, facts);
  files.commit();
  fmt::print("wrote {} in {:.2f} s\n", a.output, seconds);
}

}  // namespace

Command add_mesh_command(CLI::App& parent, const Invocation& invocation) {
  CLI::App* app = parent.add_subcommand(
      "mesh", "prepare a macro mesh for bi-scale materials: subdivision, world-length uvs, normals (OBJ)");
  auto a = std::make_shared<MeshArgs>();
  app->add_option("IN", a->input,
                  "input mesh: .obj (with .mtl), .ply, or through Open Asset Import .gltf/.glb, .fbx, .stl, .dae (its "
                  "meshes in world space, each face keeping its material's name)");
  app->add_option("--uv-set", a->uv_set, "which of IN's uv sets becomes the mesh's uvs (glTF, FBX, COLLADA)")
      ->check(CLI::Range(0, 7))
      ->capture_default_str();
  app->add_option("--procedural", a->procedural, "generated mesh instead of IN: cloth (draped sheet) or plane")
      ->check(CLI::IsMember({"cloth", "plane"}));
  app->add_option("-o,--output", a->output, "output mesh (.obj)")->required();
  app->add_option("--subdivide", a->subdivide, "levels of Loop subdivision")
      ->check(CLI::Range(0, 6))
      ->capture_default_str();
  app->add_option("--charts", a->charts,
                  "keep: the mesh's own uvs; auto: an automatic atlas (default: keep if the "
                  "mesh has uvs, else auto)")
      ->check(CLI::IsMember({"auto", "keep"}));
  app->add_option("--max-chart-angle", a->max_chart_angle,
                  "auto: largest angle between a triangle's normal and its chart's mean normal, degrees")
      ->check(CLI::Range(1.0, 89.0))
      ->capture_default_str();
  app->add_option("--size", a->plane_size, "plane: side length (at most 1e15, as every coordinate)")
      ->check(CLI::Validator(
          [](const std::string& v) -> std::string {
            const double x = std::atof(v.c_str());
            return x > 0 && x <= kMaxCoordinate ? "" : "expected a side length in (0, 1e15], got " + v;
          },
          "(0, 1e15]"))
      ->capture_default_str();
  app->add_option("--fine", a->plane_fine,
                  "plane: graded: --quads across the central FINE x FINE square, each ring beyond 1.3x wider "
                  "(a ground for precomputed transfer, fine where shadows fall); 0: uniform")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app->add_option("--quads", a->plane_quads, "plane: quads along each side (with --fine: across the fine square)")
      ->check(CLI::Range(1, 4096))
      ->capture_default_str();
  app->add_option("--regions", a->regions,
                  "AXIS VALUE BELOW ABOVE: two material regions (usemtl groups, for a scene's 'regions'), the "
                  "triangles whose centroid's AXIS coordinate (x, y or z, before any transform) is below VALUE "
                  "and the rest; replaces the mesh's MTL materials")
      ->expected(4);
  return {app, [a, invocation] { run_mesh(*a, invocation); }};
}

}  // namespace brt
