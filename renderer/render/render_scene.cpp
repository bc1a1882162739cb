#include "renderer/render/render_scene.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <map>

#include "core/util/error.h"

namespace brt {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Embree's context with the ray kind appended, so filter functions know what is asking.
struct RayContext {
  RTCIntersectContext base;
  brt_ray_kind kind;
  double travelled = 0;  // added to the distances plugins see (RenderScene::intersect)
  // The hit records of the traced rays, by ray id, whose ray_state the filter hands the
  // plugin; null for rays whose state nothing reads after (shadow rays, queries).
  SurfaceHit* records = nullptr;
};

Vec3 interpolate3(const std::vector<float>& data, const std::uint32_t* i, double b1, double b2) {
  const double b0 = 1 - b1 - b2;
  auto at = [&](std::uint32_t v) { return Vec3{data[3 * v], data[3 * v + 1], data[3 * v + 2]}; };
  return b0 * at(i[0]) + b1 * at(i[1]) + b2 * at(i[2]);
}

void to_floats(Vec3 v, float* out) {
  out[0] = static_cast<float>(v.x);
  out[1] = static_cast<float>(v.y);
  out[2] = static_cast<float>(v.z);
}

// A ray's direction as the plugin sees it: Embree's float direction made unit again (in
// double); returns its length. Candidate hits in the filter and the kept hit given to
// shade use this one formula, so a plugin sees the same bits for the same ray in both.
double unit_direction(const float d[3], float out[3]) {
  const double len = std::sqrt(double(d[0]) * d[0] + double(d[1]) * d[1] + double(d[2]) * d[2]);
  for (int c = 0; c < 3; ++c) out[c] = static_cast<float>(d[c] / len);
  return len;
}

}  // namespace

RenderScene::RenderScene(const Scene& scene, const std::vector<std::string>& plugin_path)
    : scene_(scene), top_(std::make_unique<EmbreeScene>(device_)) {
  std::map<std::string, std::shared_ptr<PluginLibrary>> libraries;
  for (const Material& m : scene.materials) {
    if (m.kind != Material::Kind::plugin) {
      plugins_.emplace_back();
      continue;
    }
    auto& library = libraries[m.plugin];
    if (!library) library = PluginLibrary::load(m.plugin, plugin_path);
    plugins_.push_back(std::make_unique<PluginInstance>(library, m.parameters_json, scene.base_dir, m.name));
  }
  for (const SceneObject& object : scene.objects)
    if (scene.materials[object.material].kind == Material::Kind::bi_scale)
      throw Error(
          fmt::format("{}: object '{}' has the bi_scale material '{}', which the path tracer renders only "
                      "as explicit geometry (brt-render --mode ground-truth)",
                      scene.file, object.name, scene.materials[object.material].name));
  for (std::uint32_t i = 0; i < scene.objects.size(); ++i) {
    if (scene.objects[i].is_instanced())
      add_instanced_object(i);
    else
      add_plain_object(i);
  }
  top_->commit("building the scene's ray-tracing structure");
  scale_ = top_->scale();
  for (const auto& plugin : plugins_) {
    has_plugins_ = has_plugins_ || plugin != nullptr;
    if (plugin) plugin->serve(this);
  }
}

RenderScene::~RenderScene() {
  for (const auto& plugin : plugins_)
    if (plugin) plugin->serve(nullptr);
}

void RenderScene::begin_frame(const brt_frame& frame) const {
  for (const auto& plugin : plugins_)
    if (plugin) plugin->begin_frame(frame);
}

void RenderScene::add_plain_object(std::uint32_t index) {
  const SceneObject& object = scene_.objects[index];
  // Plugin materials apply to whole objects (the scene loader never mixes them per face).
  const PluginInstance* plugin = object.triangle_materials.empty() ? plugin_of(object.material) : nullptr;
  FilterBinding* binding = nullptr;
  if (plugin) {
    const std::vector<float> tangents = compute_tangents(object.mesh);
    brt_mesh_view view{static_cast<std::uint32_t>(object.mesh.vertex_count()),
                       static_cast<std::uint32_t>(object.mesh.triangle_count()),
                       object.mesh.positions.data(),
                       object.mesh.normals.data(),
                       object.mesh.uvs.empty() ? nullptr : object.mesh.uvs.data(),
                       tangents.data(),
                       object.mesh.indices.data(),
                       object.name.c_str(),
                       sizeof(brt_mesh_view)};
    plugins_[object.material]->bind_mesh(index, view);
    // A mesh whose every hit the plugin keeps gets no filter (ABI 1.4): Embree then keeps
    // its hits without a call per candidate.
    if (plugin->filters_hits(index)) {
      bindings_.push_back(std::make_unique<FilterBinding>(
          FilterBinding{plugin, &object, index, plugin->accept_needs(index), plugin->ray_state_size()}));
      binding = bindings_.back().get();
    }
  }
  const unsigned id = top_->add_triangles(object.mesh, binding);
  if (binding) {
    RTCGeometry g = rtcGetGeometry(top_->get(), id);
    rtcSetGeometryIntersectFilterFunction(g, &RenderScene::plugin_filter);
    rtcSetGeometryOccludedFilterFunction(g, &RenderScene::plugin_filter);
    rtcCommitGeometry(g);
  }
  if (placements_.size() <= id) placements_.resize(id + 1);
  const bool shades_itself = plugin && !plugin->surface_model();
  const std::uint32_t shade_fields = shades_itself ? plugin->shade_needs(index) : kEveryHitField;
  // A path's last vertex on a host surface adds only its emission, whose front-side test
  // needs the geometric normal: nothing where the object does not emit.
  const std::uint32_t last_fields = shades_itself ? shade_fields : object.emits(scene_.materials) ? kEveryHitField : 0u;
  placements_[id] = {index, nullptr, shade_fields, last_fields};
}

void RenderScene::add_instanced_object(std::uint32_t index) {
  const SceneObject& object = scene_.objects[index];
  tiles_.push_back(std::make_unique<EmbreeScene>(device_));
  tiles_.back()->add_triangles(object.mesh, nullptr);
  tiles_.back()->commit("building meso tile '" + object.name + "'");
  for (const Affine& a : object.instances) {
    RTCGeometry g = rtcNewGeometry(device_.get(), RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(g, tiles_.back()->get());
    const float m[12] = {static_cast<float>(a.m[0][0]), static_cast<float>(a.m[0][1]), static_cast<float>(a.m[0][2]),
                         static_cast<float>(a.t.x),     static_cast<float>(a.m[1][0]), static_cast<float>(a.m[1][1]),
                         static_cast<float>(a.m[1][2]), static_cast<float>(a.t.y),     static_cast<float>(a.m[2][0]),
                         static_cast<float>(a.m[2][1]), static_cast<float>(a.m[2][2]), static_cast<float>(a.t.z)};
    rtcSetGeometryTransform(g, 0, RTC_FORMAT_FLOAT3X4_ROW_MAJOR, m);
    rtcCommitGeometry(g);
    const unsigned id = rtcAttachGeometry(top_->get(), g);
    rtcReleaseGeometry(g);
    if (placements_.size() <= id) placements_.resize(id + 1);
    placements_[id] = {index, &a};
  }
  device_.check("instancing meso tile '" + object.name + "'");
}

// Called by Embree for the candidate hits on a plugin object (up to 16 lanes, the valid
// ones of a packet), for camera, indirect and shadow rays; rejecting sets valid to 0 and
// traversal continues behind the surface. The plugin is asked about them all at once.
void RenderScene::plugin_filter(const RTCFilterFunctionNArguments* args) {
  const auto* binding = static_cast<const FilterBinding*>(args->geometryUserPtr);
  const auto* context = reinterpret_cast<const RayContext*>(args->context);
  const TriangleMesh& mesh = binding->object->mesh;
  constexpr unsigned kLanes = 16;
  brt_hit hits[kLanes];
  const brt_hit* asked[kLanes] = {};
  std::int32_t keep[kLanes];
  unsigned lane[kLanes], count = 0;
  // States of rays nothing reads after (the plugin may still write them).
  SurfaceHit::RayState scratch[kLanes];
  for (unsigned i = 0; i < args->N && i < kLanes; ++i) {
    if (args->valid[i] == 0) continue;
    brt_hit& h = hits[count];
    h = brt_hit{};
    h.mesh_id = binding->mesh_id;
    h.triangle = RTCHitN_primID(args->hit, args->N, i);
    h.barycentric[0] = RTCHitN_u(args->hit, args->N, i);
    h.barycentric[1] = RTCHitN_v(args->hit, args->N, i);
    const float t = RTCRayN_tfar(args->ray, args->N, i);
    const float d[3] = {RTCRayN_dir_x(args->ray, args->N, i), RTCRayN_dir_y(args->ray, args->N, i),
                        RTCRayN_dir_z(args->ray, args->N, i)};
    if (binding->needs & BRT_HIT_POSITION) {
      const float o[3] = {RTCRayN_org_x(args->ray, args->N, i), RTCRayN_org_y(args->ray, args->N, i),
                          RTCRayN_org_z(args->ray, args->N, i)};
      for (int c = 0; c < 3; ++c) h.position[c] = o[c] + t * d[c];
    }
    const double len = unit_direction(d, h.ray_direction);
    h.distance = static_cast<float>(context->travelled + t * len);
    const std::uint32_t* tri = &mesh.indices[3 * h.triangle];
    if (binding->needs & BRT_HIT_NORMAL)
      to_floats(normalized(interpolate3(mesh.normals, tri, h.barycentric[0], h.barycentric[1])), h.normal);
    if ((binding->needs & BRT_HIT_UV) && !mesh.uvs.empty()) {
      const double b0 = 1.0 - h.barycentric[0] - h.barycentric[1];
      for (int c = 0; c < 2; ++c)
        h.uv[c] = static_cast<float>(b0 * mesh.uvs[2 * tri[0] + c] + h.barycentric[0] * mesh.uvs[2 * tri[1] + c] +
                                     h.barycentric[1] * mesh.uvs[2 * tri[2] + c]);
    }
    h.ray_kind = context->kind;
    h.struct_size = sizeof(brt_hit);
    if (binding->ray_state_size > 0)
      h.ray_state =
          context->records ? context->records[RTCRayN_id(args->ray, args->N, i)].ray_state.bytes : scratch[count].bytes;
    asked[count] = &h;
    keep[count] = 1;
    lane[count++] = i;
  }
  binding->plugin->accept(asked, count, keep);
  for (unsigned k = 0; k < count; ++k)
    if (!keep[k]) args->valid[lane[k]] = 0;
}

bool RenderScene::intersect(Vec3 origin, Vec3 direction, double t_max, brt_ray_kind kind, SurfaceHit& hit,
                            double travelled) const {
  RayContext context;
  rtcInitIntersectContext(&context.base);
  context.kind = kind;
  context.travelled = travelled;
  context.records = &hit;
  RTCRayHit r = make_ray(origin, direction, t_max);
  rtcIntersect1(top_->get(), &context.base, &r);
  if (r.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
  fill_hit(placement(r.hit.geomID, r.hit.instID[0]), r.hit.primID, r.hit.u, r.hit.v, r.ray.tfar, hit);
  return true;
}

void RenderScene::intersect_camera_packet(Vec3 origin, const Vec3* directions, int count, bool* found, SurfaceHit* hits,
                                          bool last_vertex) const {
  RayContext context;
  rtcInitIntersectContext(&context.base);
  context.base.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  context.kind = BRT_RAY_CAMERA;
  context.records = hits;
  alignas(64) RayHitPacket packet;
  alignas(64) int valid[kPacket];
  for (int i = 0; i < kPacket; ++i) {
    const bool active = i < count;
    valid[i] = active ? -1 : 0;
    set_packet_ray(packet, i, origin, active ? directions[i] : Vec3{0, 0, 1}, kInfinity);
    packet.ray.id[i] = static_cast<unsigned>(i);  // the lane's record, for the filter
  }
  rtcIntersect16(valid, top_->get(), &context.base, &packet);
  for (int i = 0; i < count; ++i) {
    found[i] = packet.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
    if (!found[i]) continue;
    const Placement& place = placement(packet.hit.geomID[i], packet.hit.instID[0][i]);
    const Vec3 ray[2] = {origin, directions[i]};
    fill_hit(place, packet.hit.primID[i], packet.hit.u[i], packet.hit.v[i], packet.ray.tfar[i], hits[i],
             last_vertex ? place.last_vertex_fields : place.camera_fields, ray);
  }
}

// The hit record of Embree's hit (primitive, barycentrics, distance) on `place`: whole, or
// partial with `fields` (the vertex loads of the others skipped: they are most of a
// record's cost, cache misses after traversal).
void RenderScene::fill_hit(const Placement& place, unsigned prim, float u, float v, float t, SurfaceHit& hit,
                           std::uint32_t fields, const Vec3* ray) const {
  const SceneObject& object = scene_.objects[place.object];
  const std::uint32_t* tri = &object.mesh.indices[3 * prim];
  const bool whole = fields == kEveryHitField;
  const double b1 = u, b2 = v;
  hit.distance = t;
  // Every field is set, 0 if not asked for: hit records are reused.
  hit.position = hit.geometric_normal = hit.shading_normal = Vec3{};
  // The shading normal falls back to the geometric one, which needs the positions.
  if (!whole && ray && (fields & (BRT_HIT_POSITION | BRT_HIT_NORMAL)) == BRT_HIT_POSITION) {
    hit.position = ray[0] + double(t) * ray[1];  // (a sharp light's shadow ray starts there)
  } else if (whole || (fields & (BRT_HIT_POSITION | BRT_HIT_NORMAL))) {
    // Plain objects are stored in world space; only instances need their transform.
    const Affine* a = place.instance;
    Vec3 p0 = object.mesh.position(tri[0]), p1 = object.mesh.position(tri[1]), p2 = object.mesh.position(tri[2]);
    if (a) {
      p0 = a->point(p0);
      p1 = a->point(p1);
      p2 = a->point(p2);
    }
    hit.position = (1 - b1 - b2) * p0 + b1 * p1 + b2 * p2;
    hit.geometric_normal = normalized(cross(p1 - p0, p2 - p0));
  }
  if (whole || (fields & BRT_HIT_NORMAL)) {
    Vec3 ns = object.mesh.normals.empty() ? Vec3{} : interpolate3(object.mesh.normals, tri, b1, b2);
    if (place.instance && !object.mesh.normals.empty()) ns = place.instance->normal(ns);
    const double ns_length = length(ns);  // one square root per hit, not two
    hit.shading_normal = ns_length > 0 ? (1 / ns_length) * ns : hit.geometric_normal;
  }
  const bool uvs = !object.mesh.uvs.empty() && (whole || (fields & BRT_HIT_UV));
  for (int c = 0; c < 2; ++c)
    hit.uv[c] = uvs ? (1 - b1 - b2) * object.mesh.uvs[2 * tri[0] + c] + b1 * object.mesh.uvs[2 * tri[1] + c] +
                          b2 * object.mesh.uvs[2 * tri[2] + c]
                    : 0.0;
  hit.barycentric[0] = u;
  hit.barycentric[1] = v;
  hit.object = place.object;
  hit.triangle = prim;
  hit.material_index = object.material_of(prim);
  hit.material = &scene_.materials[hit.material_index];
  hit.partial = !whole;
}

void RenderScene::complete(SurfaceHit& hit) const {
  if (!hit.partial) return;
  // Partial records come only from plain objects (Placement::camera_fields).
  fill_hit(Placement{hit.object, nullptr}, hit.triangle, hit.barycentric[0], hit.barycentric[1],
           static_cast<float>(hit.distance), hit);
}

bool RenderScene::occluded(Vec3 origin, Vec3 direction, double t_max) const {
  RayContext context;
  rtcInitIntersectContext(&context.base);
  context.kind = BRT_RAY_SHADOW;
  RTCRayHit r = make_ray(origin, direction, t_max);
  rtcOccluded1(top_->get(), &context.base, &r.ray);
  return r.ray.tfar < 0;  // Embree sets tfar to -inf on occlusion
}

brt_hit RenderScene::plugin_hit(const SurfaceHit& hit, Vec3 direction, brt_ray_kind kind, double travelled) const {
  brt_hit h{};
  h.mesh_id = hit.object;
  h.triangle = hit.triangle;
  h.barycentric[0] = hit.barycentric[0];
  h.barycentric[1] = hit.barycentric[1];
  to_floats(hit.position, h.position);
  to_floats(hit.shading_normal, h.normal);
  h.uv[0] = static_cast<float>(hit.uv[0]);
  h.uv[1] = static_cast<float>(hit.uv[1]);
  float d[3];
  to_floats(direction, d);  // as the ray went to Embree
  unit_direction(d, h.ray_direction);
  h.distance = static_cast<float>(travelled + hit.distance);
  h.ray_kind = kind;
  h.struct_size = sizeof(brt_hit);
  const PluginInstance* plugin = plugin_of(hit.material_index);
  h.ray_state = plugin && plugin->ray_state_size() > 0 ? hit.ray_state.bytes : nullptr;
  return h;
}

namespace {
Vec3 ray_point(const float* p) { return {p[0], p[1], p[2]}; }
}  // namespace

void RenderScene::occluded(const brt_ray* rays, std::uint32_t count, std::uint8_t* occluded) const {
  if (count == 1) {  // a lone ray: no packet to fill
    const brt_ray& r = rays[0];
    const Vec3 d = ray_point(r.direction);
    occluded[0] =
        r.t_max > r.t_min && this->occluded(ray_point(r.origin) + double(r.t_min) * d, d, double(r.t_max) - r.t_min);
    return;
  }
  // Packets: a plugin's batch is its camera packet's shadow rays (neighbouring pixels
  // towards the same lights), which Embree traverses together (measured: 0.6 of the time of
  // one at a time); each lane is the ray the one-ray query traces.
  RayContext context;
  rtcInitIntersectContext(&context.base);
  context.base.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  context.kind = BRT_RAY_SHADOW;
  for (std::uint32_t first = 0; first < count; first += kPacket) {
    alignas(64) RayHitPacket packet;
    alignas(64) int valid[kPacket];
    for (std::uint32_t i = 0; i < std::uint32_t(kPacket); ++i) {
      const brt_ray* r = first + i < count ? &rays[first + i] : nullptr;
      valid[i] = r && r->t_max > r->t_min ? -1 : 0;
      if (!valid[i]) {
        set_packet_ray(packet, int(i), {}, {0, 0, 1}, 0);
        continue;
      }
      const Vec3 d = ray_point(r->direction);
      set_packet_ray(packet, int(i), ray_point(r->origin) + double(r->t_min) * d, d, double(r->t_max) - r->t_min);
    }
    rtcOccluded16(valid, top_->get(), &context.base, &packet.ray);
    for (std::uint32_t i = 0; i < std::uint32_t(kPacket) && first + i < count; ++i)
      occluded[first + i] = valid[i] && packet.ray.tfar[i] < 0;  // Embree sets tfar to -inf on occlusion
  }
}

void RenderScene::intersect(const brt_ray* rays, std::uint32_t count, brt_hit* hits, std::uint32_t hit_size,
                            std::uint8_t* found) const {
  SurfaceHit hit;
  for (std::uint32_t i = 0; i < count; ++i) {
    const brt_ray& r = rays[i];
    const Vec3 d = ray_point(r.direction), o = ray_point(r.origin) + double(r.t_min) * d;
    found[i] = r.t_max > r.t_min && intersect(o, d, double(r.t_max) - r.t_min, BRT_RAY_INDIRECT, hit);
    if (!found[i]) continue;
    hit.distance += r.t_min;  // along the caller's ray
    brt_hit h = plugin_hit(hit, d, BRT_RAY_INDIRECT);
    h.ray_state = nullptr;  // the query's ray is not the caller's
    std::memcpy(reinterpret_cast<unsigned char*>(hits) + std::size_t(i) * hit_size, &h,
                std::min<std::size_t>(hit_size, sizeof h));
  }
}

}  // namespace brt
