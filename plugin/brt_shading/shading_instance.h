#pragma once
// One brt_shading material (docs/design.md, "Run-time"): a bi-scale material asset on the
// meshes bound to it, rendered in BRT mode from a precomputed transfer (spec §9.2.2
// run-time steps): per frame every vertex's r_p = T_p A l (core/runtime/vertex_radiance.h);
// per hit the VOTF's occlusion rule rejects rays where the meso-structure has holes
// (BiScaleSurface::stops, the rule the transfer precompute used), and a kept hit is shaded
// by its texel's light weights for the view dotted with r_p interpolated over its triangle.
//
// A Lambert object of the transfer (a flat rank-1 material, core/meso/flat_lambert.h) is
// shaded the same way: albedo / pi times its interpolated r_p, the irradiance with the
// scene's shadows and bounces; it keeps every hit.
//
// Mode "path" (bi-scale path tracing, ABI 1.2) instead makes the instance a surface model
// inside the host's path tracer: eval is the material's BTF for a pair of directions at the
// hit (tile frame, texel interpolated; light from behind where the material has lights
// below), sampling is cosine-weighted about the normal (half uniform over the sphere for a
// material lit from below), and the occlusion rule still decides every hit. No transfer or
// lighting is read. Both sides reflect: a material with views below is looked up there as
// it is, any other's inner side is the tile mirrored through the surface (facing_point).
//
// Parameters (JSON object, every key checked):
//   "material":  the material asset (.brt from brt-compress material), or "lambert"
//   "tile_size": world length of one tile (> 0; must equal the transfer's); not for lambert
//   "albedo":    lambert only: [r, g, b] in [0, 1] (default 0.8)
//   "mode":      "brt" (default) or "path"
//   "votf":      false: baseline without the VOTF (every hit kept: no holes, no
//                silhouettes); default true
//   "transfer":  brt mode: the Transfer asset (brt-compress transfer) of this scene
//   "lighting":  brt mode: the SRBF lighting asset (brt-compress light)
//   "rotate_y":  degrees the environment is turned about +y (default 0), until the host's
//                first begin_frame (ABI 1.1) gives the frame's rotation
//   "pixel_angle": brt mode: the angle (radians, >= 0) a camera ray's pixel spans: the
//                footprint (distance x pixel_angle) picks the level of the light-weight
//                mipmap a camera hit is shaded from. 0 (default): the texels themselves
//   "sharp_lights": brt mode: at most this many sharp lights (default 0: none): the
//                lighting's lobes far narrower than the transfer's (a sun) are shaded as
//                delta lights with visibility traced per hit through the host's occlusion
//                service (ABI 1.6; core/runtime/sharp_lights.h), the rest through the
//                transfer. Without "indirect_transfer" their light is direct only (what
//                they send on by bounces is lost); with it their bounce light is added
//                through that transfer (see README). Without the service (an older host)
//                everything goes through the transfer
//   "indirect_transfer": brt mode, with sharp lights: the scene's transfer of its bounces
//                only (brt-compress transfer --indirect) at the same SRBF set
//   "visibility_aa": brt mode, with pixel_angle > 0: visibility anti-aliasing (ABI 1.3):
//                camera rays keep every hit whose footprint reaches covered
//                meso-structure and report the covered fraction. Default false: the 0/1
//                occlusion rule
// Relative paths are resolved against the scene's folder.
#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "brt/shading_plugin.h"
#include "core/asset/transfer_asset.h"
#include "core/meso/bi_scale_surface.h"
#include "core/meso/flat_lambert.h"
#include "core/runtime/sharp_lights.h"
#include "core/runtime/vertex_radiance.h"

namespace brt {

class ShadingInstance {
 public:
  // `host`: the host's services (ABI 1.6), or null for a host older than 1.6 (whose hits
  // then have no ray state).
  ShadingInstance(const std::string& parameters_json, const std::string& base_dir, const brt_host_services* host);
  // Not movable: the evaluator refers to the material it holds.
  ShadingInstance(const ShadingInstance&) = delete;
  ShadingInstance& operator=(const ShadingInstance&) = delete;

  // What accept() found for the hit it kept on a ray, in the ray's state (ABI 1.6): the
  // host gives shade and coverage the state of the ray whose hit they are given, so they
  // reuse its surface point and located view instead of interpolating the frame and
  // walking the view triangulation again.
  struct KeptHit {
    std::uint64_t owner = 0;  // ShadingInstance::id_
    std::uint32_t mesh_id = 0, triangle = 0;
    float b1 = 0, b2 = 0, direction[3] = {0, 0, 0};
    BiScaleSurface::Lookup lookup;
    bool front = false;   // the ray arrived from the outer side: the located view is -direction
    double coverage = 1;  // with visibility anti-aliasing, the covered fraction of its pixel
  };

  // Refuses a mesh the transfer was not made for (name, vertex count, mesh CRC, uvs,
  // normals) or a transfer made for another material, tile size or Lambert albedo. The
  // parameter "scene_objects" (the names of every object of the host's scene) refuses a
  // transfer made for a scene with other objects.
  void bind(std::uint32_t mesh_id, const brt_mesh_view& mesh);
  // Relights every bound mesh for the frame's environment rotation (which replaces
  // rotate_y: the host's frame says the whole turn).
  void begin_frame(const brt_frame& frame);
  bool accept(const brt_hit& hit) const;
  // accept() is true for every hit (a Lambert object, no VOTF, or "votf": false): the host
  // need not ask.
  bool keeps_every_hit() const { return lambert() || !votf_ || !evaluator_->has_votf(); }
  // The fraction of its pixel a camera hit covers (1 without anti-aliasing, for other rays
  // and for Lambert objects).
  double coverage(const brt_hit& hit) const;
  bool surface_model() const { return path_; }
  // The hit fields (BRT_HIT_*) shading reads. Shade and coverage interpolate the surface
  // from the bound mesh themselves (triangle and barycentrics); sharp lights need the
  // position for their shadow rays and, on Lambert objects, the normal for their cosine (a
  // bi-scale surface's comes from its own frame: not asking saves the host a normal
  // interpolation per camera hit, three more vertex loads).
  std::uint32_t hit_fields() const {
    if (sharp_.empty()) return 0;
    return lambert() ? BRT_HIT_POSITION | BRT_HIT_NORMAL : BRT_HIT_POSITION;
  }
  // Path mode: f(wo, wi) cos(theta_i) (world directions away from the hit), the density of
  // sample, and a cosine-weighted direction about the normal on the ray's side; for a
  // material lit from below (light through the structure from behind, bonn162 lights),
  // wi on the far side too, and then sample picks a direction uniformly over the sphere
  // with probability kUniformShare.
  Rgb eval(const brt_hit& hit, Vec3 wo, Vec3 wi) const;
  double pdf(const brt_hit& hit, Vec3 wi) const;
  Vec3 sample(const brt_hit& hit, double u1, double u2) const;
  // radiance + 3 i for *hits[i] seen from views + 3 i (ABI 1.7 shade_hits; shade is count
  // 1): the sharp lights' shadow rays of all the hits go to the host in one query per light,
  // so that a camera packet's rays to one light are traced together.
  void shade(const brt_hit* const* hits, std::uint32_t count, const float* views, float* radiance) const;

 private:
  struct BoundMesh {
    std::vector<std::uint32_t> indices;
    float ray_epsilon = 0;  // where a sharp light's shadow ray starts along it (1e-4 of the mesh's size)
    std::unique_ptr<BiScaleSurface> surface;
    std::unique_ptr<VertexRadiance> radiance;
    std::unique_ptr<VertexRadiance> sharp_indirect;  // the indirect transfer's r_p of the sharp lobes
  };
  // r_p for the frame's lighting: the smooth part's through the transfer, plus with an
  // indirect transfer the sharp lobes' bounce light.
  void relight(BoundMesh& mesh) const;
  // A mesh the host bound (it only ever passes ids it bound): an index, not a search, since
  // every hit asks.
  const BoundMesh& mesh(std::uint32_t id) const { return *meshes_[id]; }

  bool lambert() const { return evaluator_ == nullptr; }
  // The ray's state of a hit from a host of ABI 1.6 or later, else null.
  KeptHit* kept(const brt_hit& hit) const {
    return ray_states_ && hit.struct_size >= sizeof(brt_hit) ? static_cast<KeptHit*>(hit.ray_state) : nullptr;
  }
  // The share of uniformly sampled directions for a material lit from below: its light
  // from behind (a wool plate: 11 % of its light from the front), and a 3D structure's
  // BTF, per unit irradiance on a surface facing the light, does not vanish towards the
  // horizon as a cosine does (with cosine sampling alone cloth_wool's largest pixel error
  // was 163, against 5 with this).
  static constexpr double kUniformShare = 0.5;
  double uniform_share() const;
  // A camera hit decided by visibility anti-aliasing's coverage rather than the 0/1 rule.
  bool anti_aliased(const brt_hit& hit) const {
    return visibility_aa_ && pixel_angle_ > 0 && hit.ray_kind == BRT_RAY_CAMERA;
  }
  SurfacePoint point(const brt_hit& hit) const {
    return mesh(hit.mesh_id).surface->point(hit.triangle, hit.barycentric[0], hit.barycentric[1]);
  }
  // The surface point in the frame of the side the ray arrived from: on the inner side the
  // tile mirrored through the surface (normal and handedness turned, so a direction's tile
  // coordinates go (x, y, z) -> (x, -y, z)), since the BTF is tabulated above the surface.
  SurfacePoint facing_point(const brt_hit& hit) const {
    SurfacePoint p = point(hit);
    const Vec3 d{hit.ray_direction[0], hit.ray_direction[1], hit.ray_direction[2]};
    if (dot(d, p.normal) > 0) p.normal = -1.0 * p.normal, p.handedness = -p.handedness;
    return p;
  }
  // lighting_ = map_lighting_ and sharp_ = map_sharp_ turned by a frame's rotation matrix
  // (row-major floats).
  void turn_lighting(const float rotation[9]);
  // The shading of one hit without the sharp lights' contributions, which go into `sharp`
  // unshadowed with their shadow rays. `located`-style reuse: at a hit the transfer has just
  // shaded for the side eval() would use, the sharp lights' BTF comes from the light weights
  // that shading blended on this thread's scratch (its view samples, texels and mip level),
  // a dot product per light instead of a second lookup (MaterialEvaluator::shaded_btf).
  struct Located {
    SurfacePoint point;
    DirectionWeights view;
  };
  struct ShadeScratch;
  Rgb shade_one(const brt_hit& hit, Vec3 view, std::uint32_t owner, ShadeScratch& scratch) const;
  void add_sharp(const brt_hit& hit, Vec3 view, const Located* located, std::uint32_t owner,
                 ShadeScratch& scratch) const;
  Rgb sharp_btf(const brt_hit& hit, Vec3 view, Vec3 light, const Located* located, EvaluationScratch& scratch) const;
  void check_bi_scale(const TransferObjectAsset& t, const brt_mesh_view& m) const;
  void check_dependencies(const TransferObjectAsset& t, const brt_mesh_view& m) const;
  void check_same_objects(const std::vector<std::string>& scene_objects) const;
  void bind_surface(BoundMesh& b, const brt_mesh_view& m) const;
  void store(std::uint32_t mesh_id, BoundMesh mesh, const brt_mesh_view& view);

  const bool ray_states_;  // the host gives each ray's state (ABI 1.6)
  std::string material_path_, transfer_path_;
  double tile_size_ = 0, pixel_angle_ = 0;
  bool path_ = false;  // mode "path"
  bool visibility_aa_ = false;
  bool votf_ = true;       // the occlusion rule decides hits
  FlatLambert lambert_{};  // lambert only
  std::uint32_t material_crc_ = 0;
  MaterialAsset material_;
  std::unique_ptr<MaterialEvaluator> evaluator_;
  // Shared by the instances that read the same file (one per material of a scene): read
  // once per process, never modified.
  std::shared_ptr<const TransferAsset> transfer_;
  LobeSet map_lighting_, lighting_;                 // as fitted to the map (its smooth part); turned to world space
  std::vector<SharpLight> map_sharp_, sharp_;       // the sharp part: as fitted; turned
  LobeSet map_sharp_lobes_, sharp_lobes_;           // the lobes it was made of (with an indirect transfer)
  std::shared_ptr<const TransferAsset> indirect_transfer_;  // null without one
  std::string indirect_transfer_path_;
  const brt_host_services* host_ = nullptr;
  float frame_rotation_[9] = {};                    // what lighting_ is turned by (row-major)
  std::vector<std::unique_ptr<BoundMesh>> meshes_;  // by mesh id; null where none is bound
  // Distinct for every instance of the process (the owner of its kept hits; an address can be reused).
  const std::uint64_t id_ = next_id_++;
  static inline std::atomic<std::uint64_t> next_id_{1};
};

}  // namespace brt
