#pragma once
// The scene as Embree sees it: one triangle geometry per plain object (in world space),
// one instanced tile scene per meso object with an instance per tile, and plugin
// materials wired into Embree's intersection and occlusion filter functions so that a
// plugin's rejected hits are holes for every kind of ray.
#include <memory>
#include <string>
#include <vector>

#include "brt/shading_plugin.h"
#include "core/scene/scene.h"
#include "core/trace/embree_device.h"
#include "renderer/plugin_host/plugin_host.h"

namespace brt {

struct SurfaceHit {
  double distance = 0;
  Vec3 position, geometric_normal, shading_normal;  // unit normals, not flipped
  double uv[2] = {0, 0};
  float barycentric[2] = {0, 0};
  std::uint32_t object = 0, triangle = 0;
  std::uint32_t material_index = 0;
  const Material* material = nullptr;
  // A camera hit has only what its path's use of it needs (the rest 0, the geometric normal
  // too) when that is not everything: on a plugin surface that shades itself, what the
  // plugin's shade reads (ABI 1.5 shade_needs); at a path's only vertex, on a surface that
  // does not emit, nothing. RenderScene::complete() fills the rest: trace_path does when the
  // path goes on.
  bool partial = false;
  // The plugin's state of the ray that found this hit (ABI 1.6 brt_hit.ray_state): what its
  // accept wrote, for its shade. Never initialised by the host (only the plugin reads it).
  struct alignas(16) RayState {
    unsigned char bytes[BRT_MAX_RAY_STATE];
  };
  mutable RayState ray_state;
};

// The scene as the services of the ABI 1.6 see it is the same: RenderScene answers their
// queries once built.
class RenderScene : public PluginQueries {
 public:
  // Loads the plugins the scene's materials name (from `plugin_path`) and binds them.
  RenderScene(const Scene& scene, const std::vector<std::string>& plugin_path);
  ~RenderScene() override;

  const Scene& scene() const { return scene_; }
  // The top-level Embree scene, for baselines that cast rays without shading.
  RTCScene embree_scene() const { return top_->get(); }
  // `travelled`: how far a camera ray came before `origin` (continued behind partly
  // covering plugin surfaces): plugins see the distance from the camera, for footprints.
  bool intersect(Vec3 origin, Vec3 direction, double t_max, brt_ray_kind kind, SurfaceHit& hit,
                 double travelled = 0) const;
  // Up to kPacket camera rays from one origin at once (an Embree packet, traversed as coherent
  // rays): the same hits as intersect() one by one, for less traversal per ray, except that
  // records may be partial (SurfaceHit::partial); `last_vertex`: the hits end their paths
  // (max_depth 1).
  static constexpr int kPacket = kPacketWidth;
  void intersect_camera_packet(Vec3 origin, const Vec3* directions, int count, bool* found, SurfaceHit* hits,
                               bool last_vertex = false) const;
  bool occluded(Vec3 origin, Vec3 direction, double t_max) const;
  // The plugins' queries (ABI 1.6 brt_host_services): shadow rays and indirect rays.
  void occluded(const brt_ray* rays, std::uint32_t count, std::uint8_t* occluded) const override;
  void intersect(const brt_ray* rays, std::uint32_t count, brt_hit* hits, std::uint32_t hit_size,
                 std::uint8_t* found) const override;
  // A partial hit record made whole: the same fields as intersect() gives.
  void complete(SurfaceHit& hit) const;

  // The plugin instance of a plugin material, else null.
  const PluginInstance* plugin_of(std::uint32_t material) const { return plugins_[material].get(); }
  // The largest coordinate magnitude of the scene: the scale of ray offsets near 0.
  double scale() const { return scale_; }
  bool has_plugins() const { return has_plugins_; }
  // Tells every plugin instance a frame begins (ABI 1.1), from one thread between frames.
  void begin_frame(const brt_frame& frame) const;
  brt_hit plugin_hit(const SurfaceHit& hit, Vec3 direction, brt_ray_kind kind, double travelled = 0) const;

 private:
  struct Placement {  // what a top-level geometry id stands for
    std::uint32_t object;
    const Affine* instance;  // null for plain objects (already in world space)
    // The BRT_HIT_* fields a camera hit's record needs: all but on a plain object whose
    // plugin shades it itself (what its shade_needs says), where the path mostly ends; and
    // when the hit is the path's last vertex: those, or none where nothing emits.
    std::uint32_t camera_fields = kEveryHitField, last_vertex_fields = kEveryHitField;
  };
  struct FilterBinding {
    const PluginInstance* plugin;
    const SceneObject* object;
    std::uint32_t mesh_id;
    std::uint32_t needs;  // the BRT_HIT_* fields the plugin's accept_hit reads
    std::uint32_t ray_state_size;
  };
  void add_plain_object(std::uint32_t index);
  // `fields`: kEveryHitField for a whole record, else a partial one with those BRT_HIT_* fields.
  // `ray`: the ray's origin and direction, when the caller has them: a partial record
  // asking for the position alone takes it along the ray (no vertex loads).
  void fill_hit(const Placement& place, unsigned prim, float u, float v, float t, SurfaceHit& hit,
                std::uint32_t fields = kEveryHitField, const Vec3* ray = nullptr) const;
  void add_instanced_object(std::uint32_t index);
  // The placement of Embree's hit: its instance's, else its geometry's.
  const Placement& placement(unsigned geom, unsigned inst) const {
    return placements_[inst != RTC_INVALID_GEOMETRY_ID ? inst : geom];
  }
  static void plugin_filter(const RTCFilterFunctionNArguments* args);

  const Scene& scene_;
  EmbreeDevice device_;
  std::unique_ptr<EmbreeScene> top_;
  std::vector<std::unique_ptr<EmbreeScene>> tiles_;
  std::vector<Placement> placements_;
  std::vector<std::unique_ptr<PluginInstance>> plugins_;  // per material
  double scale_ = 1;
  bool has_plugins_ = false;
  std::vector<std::unique_ptr<FilterBinding>> bindings_;
};

}  // namespace brt
