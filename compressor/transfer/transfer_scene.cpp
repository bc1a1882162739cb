#include "compressor/transfer/transfer_scene.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "core/math/constants.h"
#include "core/meso/tile_coordinates.h"
#include "core/trace/ray_offset.h"
#include "core/util/error.h"

namespace brt {

void TransferObject::light_basis(Vec3 light, float* out) const {
  if (surface)
    evaluator->light_basis(light, out);
  else
    out[0] = FlatLambert::light_basis(light);
}

void TransferObject::light_weights(std::uint32_t triangle, double b1, double b2, Vec3 towards_viewer, float* out,
                                   EvaluationScratch& scratch) const {
  if (!surface) return lambert.light_weights(out);
  const SurfacePoint p = surface->point(triangle, b1, b2);
  evaluator->light_weights(to_tile_frame(towards_viewer, p.tangent, p.normal, p.handedness), p.s, p.t, out, scratch);
}

Vec3 TransferObject::VertexFrame::to_tile(Vec3 d) const { return to_tile_frame(d, tangent, normal, handedness); }

TransferObject::VertexFrame TransferObject::vertex_frame(std::size_t v, double scene_scale) const {
  const TriangleMesh& m = object->mesh;
  VertexFrame f;
  const Vec3 t = tangents.empty() ? Vec3{} : Vec3{tangents[4 * v], tangents[4 * v + 1], tangents[4 * v + 2]};
  const TileFrame frame = tile_frame(m.normal(v), t, tangents.empty() ? 1.0 : tangents[4 * v + 3]);
  f.normal = frame.normal;
  f.tangent = frame.tangent;
  f.handedness = frame.handedness;
  f.origin = offset_ray_origin(m.position(v), f.normal, scene_scale);
  f.origin_below = offset_ray_origin(m.position(v), -1.0 * f.normal, scene_scale);
  return f;
}

Vec3 TransferObject::normal(std::uint32_t triangle, double b1, double b2) const {
  const TriangleMesh& m = object->mesh;
  const std::uint32_t* i = &m.indices[3 * triangle];
  return normalized((1 - b1 - b2) * m.normal(i[0]) + b1 * m.normal(i[1]) + b2 * m.normal(i[2]));
}

TransferScene::TransferScene(const Scene& scene, bool meso_visibility, bool unoccluded)
    : embree_(device_), unoccluded_(unoccluded) {
  objects_.reserve(scene.objects.size());
  for (const SceneObject& o : scene.objects) {
    const Material& m = scene.materials[o.material];
    if (m.kind != Material::Kind::bi_scale && !is_flat_lambert(m, o))
      throw Error(
          fmt::format("{}: object '{}': material '{}' cannot take part in a transfer (expected bi_scale or a "
                      "non-emitting lambert material on a mesh object)",
                      scene.file, o.name, m.name));
    TransferObject t;
    t.object = &o;
    if (m.kind == Material::Kind::bi_scale) {
      t.tangents = compute_tangents(o.mesh);
      t.evaluator = std::make_unique<MaterialEvaluator>(*m.bi_scale.material);
      const SurfaceArrays arrays{o.mesh.vertex_count(), o.mesh.normals.data(), o.mesh.uvs.data(), t.tangents.data(),
                                 o.mesh.indices.data()};
      t.surface = std::make_unique<BiScaleSurface>(arrays, m.bi_scale.tile_size, *t.evaluator);
      const LightBasis& basis = t.evaluator->light_basis();
      t.light_rows.resize(static_cast<Eigen::Index>(basis.size()), static_cast<Eigen::Index>(basis.tabulated_count()));
      for (std::size_t j = 0; j < basis.tabulated_count(); ++j)
        basis.tabulated(j, t.light_rows.col(static_cast<Eigen::Index>(j)).data());
      grey_ = grey_ && t.evaluator->grey();
    } else {
      t.lambert = {m.bsdf.albedo};
      grey_ = grey_ && t.lambert.grey();
    }
    objects_.push_back(std::move(t));
  }
  for (std::uint32_t i = 0; i < objects_.size(); ++i) {
    TransferObject& t = objects_[i];
    const unsigned id = embree_.add_triangles(t.object->mesh, &t);
    if (object_of_geometry_.size() <= id) object_of_geometry_.resize(id + 1);
    object_of_geometry_[id] = i;
    if (t.bi_scale() && meso_visibility && t.evaluator->has_votf()) {
      RTCGeometry g = rtcGetGeometry(embree_.get(), id);
      rtcSetGeometryOccludedFilterFunction(g, &TransferScene::occlusion_filter);
      rtcSetGeometryIntersectFilterFunction(g, &TransferScene::occlusion_filter);
      rtcCommitGeometry(g);
    }
  }
  embree_.commit("building the transfer scene");
  scale_ = embree_.scale();
}

void TransferScene::occlusion_filter(const RTCFilterFunctionNArguments* args) {
  const auto* t = static_cast<const TransferObject*>(args->geometryUserPtr);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    const Vec3 d{RTCRayN_dir_x(args->ray, args->N, i), RTCRayN_dir_y(args->ray, args->N, i),
                 RTCRayN_dir_z(args->ray, args->N, i)};
    if (!t->surface->stops(RTCHitN_primID(args->hit, args->N, i), RTCHitN_u(args->hit, args->N, i),
                           RTCHitN_v(args->hit, args->N, i), d))
      args->valid[i] = 0;
  }
}

bool TransferScene::escapes(Vec3 origin, Vec3 direction) const {
  if (unoccluded_) return true;
  RTCRayHit r = make_ray(origin, direction, std::numeric_limits<double>::infinity());
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcOccluded1(embree_.get(), &context, &r.ray);
  return r.ray.tfar >= 0;  // Embree sets tfar to -inf when something blocks
}

bool TransferScene::first_hit(Vec3 origin, Vec3 direction, Hit& hit) const {
  if (unoccluded_) return false;
  RTCRayHit r = make_ray(origin, direction, std::numeric_limits<double>::infinity());
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcIntersect1(embree_.get(), &context, &r);
  if (r.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
  hit.object = object_of_geometry_[r.hit.geomID];
  hit.triangle = r.hit.primID;
  hit.b1 = r.hit.u;
  hit.b2 = r.hit.v;
  hit.position = origin + static_cast<double>(r.ray.tfar) * direction;
  return true;
}

}  // namespace brt
