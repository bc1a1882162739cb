// SceneDescription -> Scene: meshes read (an OBJ's MTL materials become scene materials),
// displaced, transformed to world space; tiles meshed (level sets) and instanced; the
// environment map loaded; bi-scale objects prepared (world-length uvs, normals). What only
// the geometry shows is checked here, naming the file and the object's key.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "core/geometry/displacement.h"
#include "core/geometry/mesh_io.h"
#include "core/geometry/vdb_mesh.h"
#include "core/image/environment_map.h"
#include "core/image/image_io.h"
#include "core/scene/scene_description.h"
#include "core/util/error.h"

namespace brt {
namespace {

bool within_extent(Vec3 p) {
  return std::abs(p.x) <= kMaxCoordinate && std::abs(p.y) <= kMaxCoordinate && std::abs(p.z) <= kMaxCoordinate;
}

void transform_mesh(TriangleMesh& mesh, const Affine& a) {
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    const Vec3 p = a.point(mesh.position(v));
    mesh.positions[3 * v] = static_cast<float>(p.x);
    mesh.positions[3 * v + 1] = static_cast<float>(p.y);
    mesh.positions[3 * v + 2] = static_cast<float>(p.z);
    if (mesh.normals.empty()) continue;
    const Vec3 n = normalized(a.normal(mesh.normal(v)));
    mesh.normals[3 * v] = static_cast<float>(n.x);
    mesh.normals[3 * v + 1] = static_cast<float>(n.y);
    mesh.normals[3 * v + 2] = static_cast<float>(n.z);
  }
}

// The transform's uniform scale factor, or 0 when it scales unevenly.
double uniform_scale(const Affine& a) {
  double lengths[3];
  for (int c = 0; c < 3; ++c)
    lengths[c] = std::sqrt(a.m[0][c] * a.m[0][c] + a.m[1][c] * a.m[1][c] + a.m[2][c] * a.m[2][c]);
  const double s = lengths[0];
  return std::fabs(lengths[1] - s) <= 1e-9 * s && std::fabs(lengths[2] - s) <= 1e-9 * s ? s : 0;
}

class Builder {
 public:
  Builder(const SceneDescription& d, Scene& scene) : d_(d), scene_(scene) {
    for (std::size_t m = 0; m < scene_.materials.size(); ++m)
      material_index_[scene_.materials[m].name] = static_cast<std::uint32_t>(m);
  }

  // Throws brt::Error "FILE: KEY: WHAT".
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw Error(d_.file + ": " + key + ": " + what);
  }

  void build_object(const ObjectDescription& o) {
    SceneObject object;
    object.name = o.name;
    std::vector<MtlMaterial> mtl;
    double uv_scale = 1;
    if (o.meso) {
      build_meso(o, object);
    } else {
      LoadedMesh loaded = load_mesh(o.mesh, o.uv_set);
      object.mesh = std::move(loaded.mesh);
      mtl = std::move(loaded.mtl);
      if (o.smooth_normals) compute_vertex_normals(object.mesh);
      if (o.displacement)
        object.mesh = displace(object.mesh, read_image(o.displacement->height), o.displacement->scale,
                               o.displacement->subdivisions, d_.file + ": " + o.key + ".displacement.height");
      transform_mesh(object.mesh, o.transform);
      uv_scale = uniform_scale(o.transform);
      check_extent(o.key + (o.has_transform ? ".transform" : ".mesh"), object.mesh, Affine{});
    }
    if (!o.regions.empty()) {
      for (SceneObject& part : split_regions(o, mtl, object)) finish_object(o, uv_scale, std::move(part));
      return;
    }
    assign_materials(o, mtl, object);
    finish_object(o, uv_scale, std::move(object));
  }

 private:
  void build_meso(const ObjectDescription& o, SceneObject& object) {
    const ObjectDescription::Meso& m = *o.meso;
    std::string ext = std::filesystem::path(m.tile).extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    object.mesh = ext == ".vdb" ? mesh_level_set(m.tile, m.grid) : load_mesh(m.tile).mesh;
    object.mesh.triangle_materials.clear();
    const Bounds b = bounds_of(object.mesh);
    const double px = m.period ? m.period->first : b.extent().x, pz = m.period ? m.period->second : b.extent().z;
    if (px <= 0 || pz <= 0) fail(o.key + ".meso.tile", "tile has no extent in x or z; give 'period'");
    for (int j = 0; j < m.nz; ++j)
      for (int i = 0; i < m.nx; ++i) {
        const Vec3 offset{(i - m.nx / 2.0) * px - b.lo.x, 0, (j - m.nz / 2.0) * pz - b.lo.z};
        object.instances.push_back(compose(o.transform, translation(offset)));
      }
    // The outermost instances bound the patch.
    check_extent(o.key + ".meso.tile", object.mesh, object.instances.front());
    check_extent(o.key + ".meso.tile", object.mesh, object.instances.back());
  }

  void finish_object(const ObjectDescription& o, double uv_scale, SceneObject object) {
    if (scene_.materials[object.material].kind == Material::Kind::bi_scale) prepare_bi_scale(o, uv_scale, object);
    for (const SceneObject& other : scene_.objects)
      if (other.name == object.name)
        fail(o.key + (o.regions.empty() ? ".name" : ".regions"),
             "another object is named '" + object.name + "' already: object names must be unique");
    scene_.objects.push_back(std::move(object));
  }

  // One object per material of the regions, named "NAME.MATERIAL", each with the triangles
  // of the MTL materials given it: every object then has one material, so a transfer, the
  // plugin and the ground truth treat each region as an object of its own (the shadows and
  // bounces between regions included). Normals, smoothing and displacement were computed on
  // the whole mesh, so the regions meet without a seam in shading.
  std::vector<SceneObject> split_regions(const ObjectDescription& o, const std::vector<MtlMaterial>& mtl,
                                         const SceneObject& whole) {
    const std::string key = o.key + ".regions";
    if (mtl.empty()) fail(key, "the mesh brings no MTL materials (usemtl groups and an mtllib) to give regions");
    std::string names;
    for (const MtlMaterial& m : mtl) names += (names.empty() ? "'" : ", '") + m.name + "'";
    constexpr std::uint32_t kNone = 0xffffffffu;
    std::vector<std::uint32_t> material_of_mtl(mtl.size(), kNone);
    for (const auto& [mtl_name, material] : o.regions) {
      const auto it = std::find_if(mtl.begin(), mtl.end(), [&](const MtlMaterial& m) { return m.name == mtl_name; });
      if (it == mtl.end()) fail(key + "." + mtl_name, "the mesh has no MTL material of that name (it has " + names + ")");
      material_of_mtl[std::size_t(it - mtl.begin())] = material_index_.at(material);
    }
    std::map<std::uint32_t, std::vector<std::uint32_t>> triangles_of;  // scene material -> triangles
    for (std::uint32_t t = 0; t < whole.mesh.triangle_count(); ++t) {
      const std::uint32_t m = whole.mesh.triangle_materials.empty() ? 0 : whole.mesh.triangle_materials[t];
      if (material_of_mtl[m] == kNone)
        fail(key, "the mesh's MTL material '" + mtl[m].name + "' has no region: give it a material");
      triangles_of[material_of_mtl[m]].push_back(t);
    }
    TriangleMesh mesh = whole.mesh;
    bool needs_normals = false;  // bi-scale shells and the plugin ABI: from the whole mesh
    for (const auto& [material, triangles] : triangles_of)
      needs_normals = needs_normals || scene_.materials[material].kind == Material::Kind::bi_scale ||
                      scene_.materials[material].kind == Material::Kind::plugin;
    if (needs_normals && mesh.normals.empty()) compute_vertex_normals(mesh);
    std::vector<SceneObject> parts;
    for (const auto& [material, triangles] : triangles_of) {
      SceneObject part;
      part.name = o.name + "." + scene_.materials[material].name;
      part.mesh = submesh(mesh, triangles);
      part.material = material;
      parts.push_back(std::move(part));
    }
    return parts;
  }

  // A bi-scale object's uvs are world lengths: they scale with the object, which must
  // therefore scale uniformly; it needs normals for its shell.
  void prepare_bi_scale(const ObjectDescription& o, double uv_scale, SceneObject& object) {
    const std::string key = o.key + (o.meso ? ".meso" : ".mesh");
    if (object.is_instanced()) fail(o.key + ".material", "a bi_scale material needs a 'mesh' object with uvs");
    if (!object.triangle_materials.empty()) fail(o.key + ".material", "a bi_scale material covers the whole object");
    if (object.mesh.uvs.empty())
      fail(key, "the mesh has no uvs, which a bi_scale material needs: parametrise it with brt-compress mesh");
    if (!(uv_scale > 0))
      fail(o.key + ".transform", "a bi_scale object takes a uniform scale only (uvs are world lengths)");
    for (float& uv : object.mesh.uvs) uv = static_cast<float>(uv * uv_scale);
    if (object.mesh.normals.empty()) compute_vertex_normals(object.mesh);
    // A tile a millionth of the object (a trillion tiles: every pixel an average) or a
    // thousand times it (one texel) is a typo, not a material.
    const Material& material = scene_.materials[object.material];
    const double size = length(bounds_of(object.mesh).extent()), tile = material.bi_scale.tile_size;
    if (!(tile >= 1e-6 * size && tile <= 1e3 * size))
      fail(o.key + ".material",
           fmt::format("material '{}': tile_size {:g} is {:.3g} times the object's size {:.3g} (its bounding box "
                       "diagonal): expected 1e-6 to 1e3 times it",
                       material.name, tile, tile / size, size));
  }

  // Every vertex (through `placement`) finite and within kMaxCoordinate: a scale of 1e300,
  // a huge translation or NaN heights would otherwise make the object vanish silently.
  void check_extent(const std::string& key, const TriangleMesh& mesh, const Affine& placement) const {
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
      const Vec3 p = placement.point(mesh.position(v));
      if (!within_extent(p))
        fail(key, fmt::format("vertex {} lies at ({:g}, {:g}, {:g}) after the transform: expected finite "
                              "coordinates within +-1e15",
                              v, p.x, p.y, p.z));
    }
  }

  void assign_materials(const ObjectDescription& o, const std::vector<MtlMaterial>& mtl, SceneObject& object) {
    if (!o.material.empty()) {
      object.material = material_index_.at(o.material);
    } else if (!mtl.empty() && !object.is_instanced()) {
      std::vector<std::uint32_t> scene_index;
      for (const MtlMaterial& m : mtl) scene_index.push_back(mtl_material(m));
      if (object.mesh.triangle_materials.empty()) {
        object.material = scene_index[0];
      } else {
        for (std::uint32_t t : object.mesh.triangle_materials) object.triangle_materials.push_back(scene_index[t]);
      }
    } else {
      fail(o.key + ".material", "missing (required unless an OBJ file brings MTL materials)");
    }
    bool plugin = false;
    for (std::size_t t = 0; t < object.mesh.triangle_count(); ++t)
      plugin = plugin || scene_.materials[object.material_of(t)].kind == Material::Kind::plugin;
    if (object.is_instanced() && (object.emits(scene_.materials) || plugin))
      fail(o.key + ".material", "meso objects take surface materials only (no emission, no plugin)");
    if (plugin && object.mesh.normals.empty()) compute_vertex_normals(object.mesh);  // the ABI passes normals
  }

  std::uint32_t mtl_material(const MtlMaterial& m) {
    const std::string name = "mtl:" + m.name;
    if (auto it = material_index_.find(name); it != material_index_.end()) return it->second;
    Material material;
    material.name = name;
    material.bsdf.albedo = {std::min(m.diffuse.r, 1.0), std::min(m.diffuse.g, 1.0), std::min(m.diffuse.b, 1.0)};
    material.emission = m.emission;
    material_index_[name] = static_cast<std::uint32_t>(scene_.materials.size());
    scene_.materials.push_back(material);
    return material_index_[name];
  }

  const SceneDescription& d_;
  Scene& scene_;
  std::map<std::string, std::uint32_t> material_index_;
};

}  // namespace

Scene build_scene(const SceneDescription& d) {
  Scene scene;
  scene.file = d.file;
  scene.base_dir = d.base_dir;
  scene.inputs = d.inputs;
  scene.brt_transfer = d.brt_transfer;
  scene.brt_lighting = d.brt_lighting;
  scene.camera = d.camera;
  scene.environment = d.environment;
  if (!d.environment_map.empty()) {
    try {
      scene.environment.map = std::make_shared<const Image>(load_environment_map(d.environment_map).image);
    } catch (const Error& e) {
      throw Error(d.file + ": environment.map: " + e.what());
    }
  }
  scene.lights = d.lights;
  scene.materials = d.materials;
  scene.integrator = d.integrator;
  Builder builder(d, scene);
  for (const ObjectDescription& o : d.objects) builder.build_object(o);
  return scene;
}

Scene load_scene(const std::string& path) { return build_scene(describe_scene(path)); }

Scene parse_scene(const std::string& json_text, const std::string& file, const std::string& base_dir) {
  return build_scene(describe_scene_text(json_text, file, base_dir));
}

}  // namespace brt
