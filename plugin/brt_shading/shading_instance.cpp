#include "plugin/brt_shading/shading_instance.h"

#include <nlohmann/json.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <mutex>

#include "core/asset/lighting_asset.h"
#include "core/json/json_fields.h"
#include "core/math/constants.h"
#include "core/meso/tile_coordinates.h"
#include "core/sphere/icosphere.h"
#include "core/srbf/gaussian.h"
#include "core/util/crc.h"
#include "core/util/error.h"

namespace brt {
namespace {

std::string resolved(const std::string& path, const std::string& base_dir) {
  const std::filesystem::path p(path);
  return p.is_absolute() || base_dir.empty() ? path : (std::filesystem::path(base_dir) / p).string();
}

// The CRC-32 `brt-compress transfer` records for a mesh (mesh_crc): its world positions, then indices.
std::uint32_t view_crc(const brt_mesh_view& m) {
  return mesh_arrays_crc32(m.positions, std::size_t(m.vertex_count) * 3, m.indices, std::size_t(m.triangle_count) * 3);
}

// A transfer file read once per process and shared by the instances that name it: a scene
// has an instance per material, and each used to hold its own copy of every object's
// transfer (twice the memory and load time with two materials). Freed with the last user.
std::shared_ptr<const TransferAsset> shared_transfer(const std::string& path) {
  static std::mutex mutex;
  static std::map<std::string, std::weak_ptr<const TransferAsset>> read;
  const std::lock_guard<std::mutex> lock(mutex);
  if (std::shared_ptr<const TransferAsset> kept = read[path].lock()) return kept;
  auto asset = std::make_shared<const TransferAsset>(read_transfer_asset(path));
  read[path] = asset;
  return asset;
}

// The evaluator's scratch on this render thread: the host calls shade and eval from its
// threads with no context of theirs to keep it in (the shading path's one thread-local).
EvaluationScratch& thread_scratch() {
  thread_local EvaluationScratch scratch;
  return scratch;
}

bool same_hit(const ShadingInstance::KeptHit& k, std::uint64_t owner, const brt_hit& h) {
  return k.owner == owner && k.front && k.mesh_id == h.mesh_id && k.triangle == h.triangle &&
         k.b1 == h.barycentric[0] && k.b2 == h.barycentric[1] && k.direction[0] == h.ray_direction[0] &&
         k.direction[1] == h.ray_direction[1] && k.direction[2] == h.ray_direction[2];
}

}  // namespace

ShadingInstance::ShadingInstance(const std::string& parameters_json, const std::string& base_dir,
                                 const brt_host_services* host)
    : ray_states_(host && host->struct_size >= sizeof(brt_host_services) && host->abi_minor >= 6),
      host_(ray_states_ && host->occluded ? host : nullptr) {
  const nlohmann::json parsed = nlohmann::json::parse(parameters_json, nullptr, false);
  if (parsed.is_discarded()) throw Error("parameters: not valid JSON");
  JsonFields p(parsed, "parameters", "");
  const std::string material = p.string("material");
  if (material == "lambert") {
    material_path_ = material;
    const Rgb albedo = p.rgb("albedo", {0.8, 0.8, 0.8});
    lambert_ = {albedo};
    if (std::min({albedo.r, albedo.g, albedo.b}) < 0 || std::max({albedo.r, albedo.g, albedo.b}) > 1)
      p.fail("albedo", "three numbers in [0, 1]");
  } else {
    material_path_ = resolved(material, base_dir);
    tile_size_ = p.number("tile_size");
    if (!(tile_size_ > 0)) p.fail("tile_size", "a positive world length");
  }
  const std::string mode = p.string("mode", "brt");
  if (mode != "brt" && mode != "path") p.fail("mode", "\"brt\" or \"path\"");
  path_ = mode == "path";
  votf_ = p.boolean("votf", true);
  if (path_ && material == "lambert") p.fail("material", "a material asset (lambert is the host's own in path mode)");
  std::string lighting_path;
  std::vector<std::string> scene_objects;
  double rotate_y = 0, lighting_scale = 1;
  int max_sharp = 0;
  if (!path_) {
    transfer_path_ = resolved(p.string("transfer"), base_dir);
    lighting_path = resolved(p.string("lighting"), base_dir);
    rotate_y = p.number("rotate_y", 0);
    lighting_scale = p.number("lighting_scale", 1);
    if (!(lighting_scale >= 0)) p.fail("lighting_scale", "a factor >= 0 (the environment's scale)");
    pixel_angle_ = p.number("pixel_angle", 0);
    if (!(pixel_angle_ >= 0 && pixel_angle_ < 1)) p.fail("pixel_angle", "radians per pixel in [0, 1)");
    visibility_aa_ = p.boolean("visibility_aa", false);
    max_sharp = p.integer("sharp_lights", 0);
    if (max_sharp < 0 || max_sharp > 64) p.fail("sharp_lights", "a count in [0, 64]");
    if (p.has("indirect_transfer")) indirect_transfer_path_ = resolved(p.string("indirect_transfer"), base_dir);
    if (p.has("scene_objects")) scene_objects = p.string_list("scene_objects");
  }
  p.finish();
  if (material != "lambert") {
    material_ = read_material_asset(material_path_);
    material_crc_ = file_crc32(material_path_);
    evaluator_ = std::make_unique<MaterialEvaluator>(material_);
  }
  if (path_) return;
  transfer_ = shared_transfer(transfer_path_);
  if (transfer_->first_order != 0)
    throw Error(transfer_path_ + ": a transfer of the bounces only (transfer --indirect) is an \"indirect_transfer\", not the "
                                 "scene's transfer");
  if (!scene_objects.empty()) check_same_objects(scene_objects);
  map_lighting_ = read_lighting_asset(lighting_path).lobes;
  for (Lobe& l : map_lighting_) l.weight = lighting_scale * l.weight;  // as the host scales the map
  if (host_ && max_sharp > 0) {
    LightingSplit split = split_sharp_lights(map_lighting_, transfer_->srbf_bandwidth, max_sharp);
    double sharp = 0, all = 0;
    for (const SharpLight& l : split.sharp) sharp += luminance(l.irradiance);
    for (const Lobe& l : map_lighting_) all += luminance(gaussian_srbf_integral(l.bandwidth) * l.weight);
    map_sharp_ = std::move(split.sharp);
    map_lighting_ = std::move(split.smooth);
    if (!indirect_transfer_path_.empty()) {
      map_sharp_lobes_ = std::move(split.sharp_lobes);
      indirect_transfer_ = shared_transfer(indirect_transfer_path_);
      if (indirect_transfer_->first_order != 1 || indirect_transfer_->bounces != transfer_->bounces ||
          indirect_transfer_->srbf_level != transfer_->srbf_level ||
          indirect_transfer_->meso_visibility != transfer_->meso_visibility)
        throw Error(fmt::format("{}: expected the bounces only (brt-compress transfer --indirect) with the "
                                "transfer's {} bounce(s) at its SRBF set ({} lobes){}; it has orders {}..{} at {} "
                                "lobes{}",
                                indirect_transfer_path_, transfer_->bounces, icosphere_size(transfer_->srbf_level),
                                transfer_->meso_visibility ? "" : " without meso-scale visibility",
                                indirect_transfer_->first_order, indirect_transfer_->bounces,
                                icosphere_size(indirect_transfer_->srbf_level),
                                indirect_transfer_->meso_visibility ? "" : " without meso-scale visibility"));
    }
    const std::string line = fmt::format("{} sharp light(s) with traced shadows, {:.1f} % of the lighting's energy",
                                         map_sharp_.size(), all > 0 ? 100 * sharp / all : 0.0);
    if (host_->log) host_->log(host_->host, BRT_LOG_INFO, line.c_str());
  }
  // Through the frame's float matrix, as a host's begin_frame turns it: a first frame at
  // rotate_y (brt-render's) then finds the lighting already turned and relights nothing.
  float m[9];
  Rotation::about_y_degrees(rotate_y).to_floats(m);
  turn_lighting(m);
}

void ShadingInstance::turn_lighting(const float rotation[9]) {
  std::copy(rotation, rotation + 9, frame_rotation_);
  const Rotation r = Rotation::from_floats(rotation);
  lighting_ = rotated(map_lighting_, r);
  sharp_ = map_sharp_;
  for (SharpLight& s : sharp_) s.direction = r.apply(s.direction);
  sharp_lobes_ = rotated(map_sharp_lobes_, r);
}

void ShadingInstance::bind(std::uint32_t mesh_id, const brt_mesh_view& m) {
  const std::string name = m.name ? m.name : "";
  if (path_) {
    if (!m.uvs) throw Error(fmt::format("object '{}': a bi-scale material needs a mesh with uvs", name));
    BoundMesh b;
    b.indices.assign(m.indices, m.indices + 3 * std::size_t(m.triangle_count));
    bind_surface(b, m);
    store(mesh_id, std::move(b), m);
    return;
  }
  std::size_t object = transfer_->objects.size();
  for (std::size_t o = 0; o < transfer_->objects.size(); ++o)
    if (transfer_->objects[o].name == name) object = o;
  if (object == transfer_->objects.size())
    throw Error(fmt::format("{}: no transfer for object '{}'", transfer_path_, name));
  const TransferObjectAsset& t = transfer_->objects[object];
  if (t.vertex_count != m.vertex_count || t.mesh_crc != view_crc(m))
    throw Error(
        fmt::format("{}: object '{}': the transfer was made for another mesh ({} vertices, CRC-32 {:08x}; this "
                    "one has {} vertices, CRC-32 {:08x})",
                    transfer_path_, name, t.vertex_count, t.mesh_crc, m.vertex_count, view_crc(m)));
  if (lambert() != (t.material == "lambert"))
    throw Error(fmt::format("{}: object '{}': the transfer was made for material {}, the scene gives it {}",
                            transfer_path_, name, t.material, material_path_));
  if (!lambert()) check_bi_scale(t, m);
  check_dependencies(t, m);
  BoundMesh b;
  b.indices.assign(m.indices, m.indices + 3 * std::size_t(m.triangle_count));
  if (!lambert()) bind_surface(b, m);
  b.radiance = std::make_unique<VertexRadiance>(*transfer_, object);
  if (indirect_transfer_) {
    std::size_t indirect = indirect_transfer_->objects.size();
    for (std::size_t o = 0; o < indirect_transfer_->objects.size(); ++o)
      if (indirect_transfer_->objects[o].name == name) indirect = o;
    if (indirect == indirect_transfer_->objects.size() || indirect_transfer_->objects[indirect].mesh_crc != t.mesh_crc ||
        indirect_transfer_->objects[indirect].material_crc != t.material_crc)
      throw Error(fmt::format("{}: no transfer of object '{}' as the transfer has it (same mesh and material)",
                              indirect_transfer_path_, name));
    b.sharp_indirect = std::make_unique<VertexRadiance>(*indirect_transfer_, indirect);
  }
  relight(b);
  store(mesh_id, std::move(b), m);
}

void ShadingInstance::relight(BoundMesh& mesh) const {
  mesh.radiance->relight(lighting_);
  if (!mesh.sharp_indirect) return;
  mesh.sharp_indirect->relight(sharp_lobes_);
  mesh.radiance->add(*mesh.sharp_indirect);
}

void ShadingInstance::store(std::uint32_t mesh_id, BoundMesh mesh, const brt_mesh_view& view) {
  Vec3 lo{1e300, 1e300, 1e300}, hi = -1.0 * lo;
  for (std::uint32_t v = 0; v < view.vertex_count; ++v) {
    const Vec3 p{view.positions[3 * v], view.positions[3 * v + 1], view.positions[3 * v + 2]};
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  mesh.ray_epsilon = static_cast<float>(1e-4 * std::max(1e-9, length(hi - lo)));
  if (meshes_.size() <= mesh_id) meshes_.resize(mesh_id + 1);
  meshes_[mesh_id] = std::make_unique<BoundMesh>(std::move(mesh));
}

void ShadingInstance::bind_surface(BoundMesh& b, const brt_mesh_view& m) const {
  b.surface = std::make_unique<BiScaleSurface>(
      SurfaceArrays{m.vertex_count, m.normals, m.uvs, m.tangents, b.indices.data()}, tile_size_, *evaluator_);
}

Rgb ShadingInstance::eval(const brt_hit& hit, Vec3 wo, Vec3 wi) const {
  // A material tabulated from below is looked up as it is; otherwise the inner side is the
  // tile mirrored through the surface.
  const SurfacePoint p = evaluator_->seen_from_below() ? point(hit) : facing_point(hit);
  const Vec3 view = to_tile_frame(wo, p.tangent, p.normal, p.handedness);
  const Vec3 light = to_tile_frame(wi, p.tangent, p.normal, p.handedness);
  const bool seen = view.y > 0 || (view.y < 0 && evaluator_->seen_from_below());
  const bool lit = light.y > 0 || (light.y < 0 && evaluator_->lit_from_below());
  if (!(seen && lit)) return {0, 0, 0};
  const Rgb f = evaluator_->btf(light, view, p.s, p.t, thread_scratch());
  return {std::max(0.0, f.r), std::max(0.0, f.g), std::max(0.0, f.b)};  // compressed BTFs can ring below zero
}

double ShadingInstance::uniform_share() const { return evaluator_->lit_from_below() ? kUniformShare : 0; }

double ShadingInstance::pdf(const brt_hit& hit, Vec3 wi) const {
  const double c = dot(facing_point(hit).normal, wi), q = uniform_share();
  return (1 - q) * std::max(0.0, c) / kPi + q / (4 * kPi);
}

Vec3 ShadingInstance::sample(const brt_hit& hit, double u1, double u2) const {
  const SurfacePoint p = facing_point(hit);
  const double q = uniform_share();
  const bool uniform = u1 < q;
  u1 = uniform ? u1 / q : (u1 - q) / (1 - q);  // reused: still uniform on [0, 1)
  // Cosine-weighted about the normal on the ray's side, or uniform over the sphere.
  const double z = uniform ? 1 - 2 * u1 : std::sqrt(std::max(0.0, 1 - u1));
  const double r = std::sqrt(std::max(0.0, 1 - z * z)), phi = 2 * kPi * u2;
  const Vec3 bitangent = p.handedness * cross(p.normal, p.tangent);
  return r * std::cos(phi) * p.tangent + r * std::sin(phi) * bitangent + z * p.normal;
}

void ShadingInstance::check_bi_scale(const TransferObjectAsset& t, const brt_mesh_view& m) const {
  if (t.material_crc != material_crc_ || t.light_basis_size != evaluator_->light_basis_size())
    throw Error(
        fmt::format("{}: object '{}': the transfer was made for another material ({}, CRC-32 {:08x}; {} has "
                    "CRC-32 {:08x})",
                    transfer_path_, t.name, t.material, t.material_crc, material_path_, material_crc_));
  if (std::fabs(t.tile_size - tile_size_) > 1e-9 * tile_size_)
    throw Error(fmt::format("{}: object '{}': the transfer was made with tile_size {:g}, the material has {:g}",
                            transfer_path_, t.name, t.tile_size, tile_size_));
  if (!m.uvs) throw Error(fmt::format("object '{}': a bi-scale material needs a mesh with uvs", t.name));
}

// The transfer holds every object of its scene's light transport (each one's shadows and
// bounce light are in the others' transfers): a scene with an object more or less renders
// light that is not there. The host says which objects its scene has.
void ShadingInstance::check_same_objects(const std::vector<std::string>& scene_objects) const {
  for (const TransferObjectAsset& t : transfer_->objects)
    if (std::find(scene_objects.begin(), scene_objects.end(), t.name) == scene_objects.end())
      throw Error(
          fmt::format("{}: the transfer has object '{}', which the scene does not: it was made for another "
                      "scene (make it again for this one)",
                      transfer_path_, t.name));
  for (const std::string& name : scene_objects)
    if (std::none_of(transfer_->objects.begin(), transfer_->objects.end(),
                     [&](const TransferObjectAsset& t) { return t.name == name; }))
      throw Error(
          fmt::format("{}: the scene has object '{}', which the transfer was not made with (its shadows and "
                      "bounce light are missing): make the transfer again for this scene",
                      transfer_path_, name));
}

// What else the transfer depends on than positions, indices and the material file.
void ShadingInstance::check_dependencies(const TransferObjectAsset& t, const brt_mesh_view& m) const {
  if (!t.has_dependencies) return;  // written before format 1.5: nothing recorded to compare
  const std::uint32_t uvs = m.uvs ? bytes_crc32(m.uvs, 2 * std::size_t(m.vertex_count) * sizeof(float)) : 0;
  const std::uint32_t normals = m.normals ? bytes_crc32(m.normals, 3 * std::size_t(m.vertex_count) * sizeof(float)) : 0;
  const std::uint32_t none = bytes_crc32(nullptr, 0);
  if (t.uv_crc != uvs && !(t.uv_crc == none && !m.uvs))
    throw Error(
        fmt::format("{}: object '{}': the transfer was made with other uvs (CRC-32 {:08x}; the scene's are "
                    "{:08x}: rotated, scaled or re-parametrised uvs turn every tile frame)",
                    transfer_path_, t.name, t.uv_crc, uvs));
  if (t.normal_crc != normals && !(t.normal_crc == none && !m.normals))
    throw Error(
        fmt::format("{}: object '{}': the transfer was made with other normals (CRC-32 {:08x}, the scene's "
                    "are {:08x})",
                    transfer_path_, t.name, t.normal_crc, normals));
  if (lambert()) {
    const double albedo[3] = {lambert_.albedo.r, lambert_.albedo.g, lambert_.albedo.b};
    for (int c = 0; c < 3; ++c)
      if (t.albedo.size() != 3 || std::fabs(t.albedo[std::size_t(c)] - albedo[c]) > 1e-9)
        throw Error(
            fmt::format("{}: object '{}': the transfer was made with Lambert albedo {}, the scene gives it "
                        "[{:g}, {:g}, {:g}] (its bounce light differs)",
                        transfer_path_, t.name,
                        t.albedo.size() == 3 ? fmt::format("[{:g}, {:g}, {:g}]", t.albedo[0], t.albedo[1], t.albedo[2])
                                             : std::string("(none)"),
                        albedo[0], albedo[1], albedo[2]));
  }
}

void ShadingInstance::begin_frame(const brt_frame& frame) {
  if (path_) return;  // the host lights a surface model itself
  // A camera orbit keeps the environment: nothing to redo.
  if (std::equal(frame.environment_rotation, frame.environment_rotation + 9, frame_rotation_)) return;
  turn_lighting(frame.environment_rotation);
  for (const auto& mesh : meshes_)
    if (mesh) relight(*mesh);
}

bool ShadingInstance::accept(const brt_hit& hit) const {
  if (keeps_every_hit()) return true;
  // A sharp light's shadow ray follows the transfer's rule: a transfer made without
  // meso-scale visibility lets no light through the holes, so neither do the traced rays.
  if (hit.ray_kind == BRT_RAY_SHADOW && transfer_ && !transfer_->meso_visibility) return true;
  const Vec3 d{hit.ray_direction[0], hit.ray_direction[1], hit.ray_direction[2]};
  const BiScaleSurface& surface = *mesh(hit.mesh_id).surface;
  BiScaleSurface::Lookup lookup;
  double covered = 1;
  if (anti_aliased(hit)) {  // kept where the footprint reaches covered meso-structure
    covered =
        surface.coverage(hit.triangle, hit.barycentric[0], hit.barycentric[1], d, hit.distance * pixel_angle_, &lookup);
    if (!(covered > 0)) return false;
  } else if (!surface.stops(hit.triangle, hit.barycentric[0], hit.barycentric[1], d, &lookup)) {
    return false;
  }
  KeptHit* k = hit.ray_kind == BRT_RAY_SHADOW ? nullptr : kept(hit);  // a shadow ray's hit is never shaded
  if (k)
    *k = {id_,
          hit.mesh_id,
          hit.triangle,
          hit.barycentric[0],
          hit.barycentric[1],
          {hit.ray_direction[0], hit.ray_direction[1], hit.ray_direction[2]},
          lookup,
          dot(d, lookup.point.normal) < 0,
          covered};
  return true;
}

double ShadingInstance::coverage(const brt_hit& hit) const {
  if (lambert() || !votf_ || !anti_aliased(hit)) return 1;
  const KeptHit* k = kept(hit);
  if (k && same_hit(*k, id_, hit)) return k->coverage;  // what accept() found for this hit
  const Vec3 d{hit.ray_direction[0], hit.ray_direction[1], hit.ray_direction[2]};
  return mesh(hit.mesh_id)
      .surface->coverage(hit.triangle, hit.barycentric[0], hit.barycentric[1], d, hit.distance * pixel_angle_);
}

// What a render thread's shade calls reuse, in one thread-local (each thread-local of a
// shared library is a call to __tls_get_addr: one per call, not several per hit): the
// evaluator's scratch, and the sharp lights' unshadowed contributions and shadow rays of a
// batch of hits, binned by light; the host traces a bin (one light's rays of neighbouring
// pixels) as packets.
struct ShadingInstance::ShadeScratch {
  struct Bin {
    std::vector<brt_ray> rays;
    std::vector<Rgb> unshadowed;
    std::vector<std::uint32_t> owner;  // the hit in the batch
  };
  std::vector<Bin> bins;
  std::vector<Rgb> sum;
  std::vector<std::uint8_t> occluded;
  EvaluationScratch evaluation;
};

void ShadingInstance::shade(const brt_hit* const* hits, std::uint32_t count, const float* views,
                            float* radiance) const {
  if (path_) {  // only a host older than ABI 1.2 asks: it cannot path trace a surface model
    std::fill_n(radiance, 3 * std::size_t(count), 0.0f);
    return;
  }
  thread_local ShadeScratch scratch;
  std::vector<ShadeScratch::Bin>& bins = scratch.bins;
  bins.resize(sharp_.size());
  for (ShadeScratch::Bin& bin : bins) bin.rays.clear(), bin.unshadowed.clear(), bin.owner.clear();
  std::vector<Rgb>& sum = scratch.sum;
  sum.resize(count);
  for (std::uint32_t i = 0; i < count; ++i)
    sum[i] = shade_one(*hits[i], {views[3 * i], views[3 * i + 1], views[3 * i + 2]}, i, scratch);
  std::vector<std::uint8_t>& occluded = scratch.occluded;
  for (const ShadeScratch::Bin& bin : bins) {
    if (bin.rays.empty()) continue;
    occluded.resize(bin.rays.size());
    host_->occluded(host_->host, bin.rays.data(), std::uint32_t(bin.rays.size()), occluded.data());
    for (std::size_t j = 0; j < bin.rays.size(); ++j)
      if (!occluded[j]) sum[bin.owner[j]] += bin.unshadowed[j];
  }
  for (std::uint32_t i = 0; i < count; ++i) {
    radiance[3 * i] = static_cast<float>(sum[i].r);
    radiance[3 * i + 1] = static_cast<float>(sum[i].g);
    radiance[3 * i + 2] = static_cast<float>(sum[i].b);
  }
}

Rgb ShadingInstance::shade_one(const brt_hit& hit, Vec3 view, std::uint32_t owner, ShadeScratch& scratch) const {
  const BoundMesh& b = mesh(hit.mesh_id);
  const double b1 = hit.barycentric[0], b2 = hit.barycentric[1], w[3] = {1 - b1 - b2, b1, b2};
  const std::uint32_t* corner = &b.indices[3 * hit.triangle];
  if (lambert()) {  // r_p is the irradiance per channel
    const float* const corners[3] = {b.radiance->at(corner[0]), b.radiance->at(corner[1]), b.radiance->at(corner[2])};
    add_sharp(hit, view, nullptr, owner, scratch);
    return lambert_.shade(corners, w);
  }
  const KeptHit* k = keeps_every_hit() ? nullptr : kept(hit);  // accept() was asked, and wrote it
  const bool reuse = k && same_hit(*k, id_, hit) && view.x == double(-hit.ray_direction[0]) &&
                     view.y == double(-hit.ray_direction[1]) && view.z == double(-hit.ray_direction[2]);
  const SurfacePoint p = reuse ? k->lookup.point : b.surface->point(hit.triangle, b1, b2);
  const Vec3 v = to_tile_frame(view, p.tangent, p.normal, p.handedness);
  const float* const r[3] = {b.radiance->at(corner[0]), b.radiance->at(corner[1]), b.radiance->at(corner[2])};
  // A camera ray's pixel footprint picks the mip level; a later path segment (a host
  // surface's bounce onto this one) has no pixel cone to go by: the texels themselves.
  const double footprint =
      hit.ray_kind == BRT_RAY_CAMERA ? b.surface->footprint_texels(v, hit.distance * pixel_angle_) : 0;
  const DirectionWeights located = reuse ? k->lookup.view : evaluator_->view_weights(v);
  const Rgb smooth =
      evaluator_->shade(located, p.s, p.t, r, w, footprint, scratch.evaluation);  // only the view's cluster rows
  // eval() would use this point and view unless it mirrors the tile for an inner side.
  const bool same_side = v.y > 0 || (v.y < 0 && evaluator_->seen_from_below());
  const Located here{p, located};
  add_sharp(hit, view, same_side ? &here : nullptr, owner, scratch);
  // Compressed transfers can ring below zero.
  return {std::max(0.0, smooth.r), std::max(0.0, smooth.g), std::max(0.0, smooth.b)};
}

Rgb ShadingInstance::sharp_btf(const brt_hit& hit, Vec3 view, Vec3 light, const Located* located,
                                EvaluationScratch& scratch) const {
  if (lambert()) {  // albedo / pi cos theta on the side seen
    Vec3 n{hit.normal[0], hit.normal[1], hit.normal[2]};
    if (dot(n, view) < 0) n = -1.0 * n;
    return std::max(0.0, dot(n, light)) / kPi * lambert_.albedo;
  }
  if (!located) return eval(hit, view, light);  // the BTF, cosine included, as bi-scale path tracing has it
  const SurfacePoint& p = located->point;  // eval()'s steps, the view already located
  const Vec3 l = to_tile_frame(light, p.tangent, p.normal, p.handedness);
  if (!(l.y > 0 || (l.y < 0 && evaluator_->lit_from_below()))) return {0, 0, 0};
  const Rgb f = evaluator_->shaded_btf(l, located->view, p.s, p.t, scratch);
  return {std::max(0.0, f.r), std::max(0.0, f.g), std::max(0.0, f.b)};
}

void ShadingInstance::add_sharp(const brt_hit& hit, Vec3 view, const Located* located, std::uint32_t owner,
                                ShadeScratch& scratch) const {
  const float epsilon = mesh(hit.mesh_id).ray_epsilon;
  for (std::size_t l = 0; l < sharp_.size(); ++l) {
    const SharpLight& light = sharp_[l];
    const Rgb c = sharp_btf(hit, view, light.direction, located, scratch.evaluation) * light.irradiance;
    if (!(luminance(c) > 0)) continue;
    ShadeScratch::Bin& bin = scratch.bins[l];
    bin.unshadowed.push_back(c);
    bin.owner.push_back(owner);
    bin.rays.push_back({{hit.position[0], hit.position[1], hit.position[2]},
                        {static_cast<float>(light.direction.x), static_cast<float>(light.direction.y),
                         static_cast<float>(light.direction.z)},
                        epsilon,
                        std::numeric_limits<float>::infinity()});
  }
}

}  // namespace brt
