#pragma once
// The scene as the transfer precompute sees it (docs/design.md, "The transfer"): every
// object's macro mesh in one Embree scene. Objects with a bi_scale material stop a ray only
// where their VOTF says covered (BiScaleSurface::stops, called from Embree's occlusion
// filter: Fig. 9.6); Lambert objects always stop it and take part as a flat rank-1
// material (core/meso/flat_lambert.h). Any other material is refused, naming the object.
#include <Eigen/Core>
#include <memory>
#include <vector>

#include "core/meso/bi_scale_surface.h"
#include "core/meso/flat_lambert.h"
#include "core/scene/scene.h"
#include "core/trace/embree_device.h"

namespace brt {

struct TransferObject {
  const SceneObject* object = nullptr;
  std::vector<float> tangents;                   // compute_tangents of the mesh
  std::unique_ptr<MaterialEvaluator> evaluator;  // bi_scale only
  std::unique_ptr<BiScaleSurface> surface;       // bi_scale only
  FlatLambert lambert;                           // Lambert only
  // bi_scale only: the light basis at each of the material's light directions,
  // light_basis_size() x lights (LightBasis::tabulated).
  Eigen::MatrixXf light_rows;
  bool bi_scale() const { return surface != nullptr; }
  std::size_t light_basis_size() const {
    return surface ? evaluator->light_basis_size() : FlatLambert::kLightBasisSize;
  }
  // The material takes light from below its surface (bonn162 lights): the transfer gathers
  // light over the whole sphere of directions instead of above the tangent plane.
  bool lit_from_below() const { return surface && evaluator->lit_from_below(); }
  // The material's underside is tabulated (bonn162 views): a hit on it sends light back.
  bool seen_from_below() const { return surface && evaluator->seen_from_below(); }
  // The light basis at tile-frame direction `light` (y = cos theta).
  void light_basis(Vec3 light, float* out) const;
  // A bi_scale material's light basis as a table (LightBasis::lookup); null for Lambert.
  const LightBasis* light_table() const { return surface ? &evaluator->light_basis() : nullptr; }
  // The light weights (3 x light_basis_size(), channel-major) of the surface at a hit seen
  // from world direction `towards_viewer`: B = light basis . weights (MaterialEvaluator).
  void light_weights(std::uint32_t triangle, double b1, double b2, Vec3 towards_viewer, float* out,
                     EvaluationScratch& scratch) const;
  // Vertex v's tile frame (unit normal, tangent orthogonal to it, handedness; Lambert
  // objects have no uvs: any tangent) and the origins of rays leaving it above and below
  // the surface.
  struct VertexFrame {
    Vec3 normal, tangent, origin, origin_below;
    double handedness = 1;
    Vec3 to_tile(Vec3 d) const;
  };
  VertexFrame vertex_frame(std::size_t v, double scene_scale) const;
  // The interpolated unit shading normal at a hit.
  Vec3 normal(std::uint32_t triangle, double b1, double b2) const;
};

class TransferScene {
 public:
  // meso_visibility false: bi_scale objects stop every ray like solid macro surfaces (the
  // baseline "transfer without meso-scale visibility"). Materials without a VOTF cover
  // everywhere, so their surfaces get no occlusion filter either way (Embree stops at the
  // first hit: a skipped test, not an approximation). unoccluded: every ray escapes and
  // none is traced, exact only for a lone convex object (nothing above a vertex's tangent
  // plane can block it, and no bounce can reach it).
  explicit TransferScene(const Scene& scene, bool meso_visibility = true, bool unoccluded = false);

  const std::vector<TransferObject>& objects() const { return objects_; }
  // Every material grey (bi_scale: MaterialEvaluator::grey; Lambert: equal albedo
  // channels): light stays grey through every bounce, so the bounce orders need one
  // channel's work (bounce_transfer.cpp copies it to the other two).
  bool grey() const { return grey_; }
  // Light from below the surface is gathered for `object`: its material is lit from
  // below, and rays are traced (unoccluded, the object itself blocks it: a convex object's
  // body lies there).
  bool gathers_below(std::size_t object) const { return objects_[object].lit_from_below() && !unoccluded_; }
  // Whether the ray from `origin` along `direction` escapes to the environment.
  bool escapes(Vec3 origin, Vec3 direction) const;

  struct Hit {
    std::uint32_t object = 0, triangle = 0;
    double b1 = 0, b2 = 0;  // barycentrics of corners 1 and 2
    Vec3 position;
  };
  // The first hit the occlusion rule accepts, if any.
  bool first_hit(Vec3 origin, Vec3 direction, Hit& hit) const;
  double scale() const { return scale_; }

 private:
  static void occlusion_filter(const RTCFilterFunctionNArguments* args);
  std::vector<std::uint32_t> object_of_geometry_;
  EmbreeDevice device_;
  EmbreeScene embree_;
  std::vector<TransferObject> objects_;
  double scale_ = 1;
  bool unoccluded_ = false;
  bool grey_ = true;
};

}  // namespace brt
