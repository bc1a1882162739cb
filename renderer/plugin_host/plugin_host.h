#pragma once
// Loading shading plugins (plugin/include/brt/shading_plugin.h) and holding their
// instances. Every failure — file not found, dlopen or dlsym failure (dlerror() quoted
// verbatim), ABI mismatch, or the plugin's own error — is a brt::Error; never a crash.
// A table's functions are read only through PluginLibrary::since(), the one version gate.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "brt/shading_plugin.h"
#include "core/math/vec3.h"

namespace brt {

// The folder of the running program (/proc/self/exe), "." when it cannot be read.
std::string executable_dir();
// Where a host program looks for plugins unless told: beside itself, then ../lib/brt
// (where cmake --install puts them).
std::vector<std::string> default_plugin_path();

// The optional brt_hit fields a plugin may declare it reads (ABI 1.4 and 1.5): all of them
// for a plugin that declares nothing.
constexpr std::uint32_t kEveryHitField = BRT_HIT_POSITION | BRT_HIT_NORMAL | BRT_HIT_UV;

class PluginLibrary {
 public:
  // `name` is a bare name, looked up as NAME.so in each folder of `search_path` in order.
  static std::shared_ptr<PluginLibrary> load(const std::string& name, const std::vector<std::string>& search_path);
  ~PluginLibrary();
  PluginLibrary(const PluginLibrary&) = delete;
  PluginLibrary& operator=(const PluginLibrary&) = delete;

  const brt_shading_plugin& table() const { return *table_; }
  // Whether the table has minor version `minor`'s fields: it says that minor or later and
  // is long enough to hold them.
  bool has(int minor) const;
  // A field of minor version `minor`, or its zero (null) when the table is older.
  template <class T>
  T since(int minor, T brt_shading_plugin::*field) const {
    return has(minor) ? table_->*field : T{};
  }
  const std::string& path() const { return path_; }

 private:
  PluginLibrary(void* handle, const brt_shading_plugin* table, std::string path)
      : handle_(handle), table_(table), path_(std::move(path)) {}
  void* handle_;
  const brt_shading_plugin* table_;
  std::string path_;
};

// What the host's services (ABI 1.6) ask of the renderer's scene; given to the instances
// once the scene is built (PluginInstance::serve).
class PluginQueries {
 public:
  virtual ~PluginQueries() = default;
  virtual void occluded(const brt_ray* rays, std::uint32_t count, std::uint8_t* occluded) const = 0;
  virtual void intersect(const brt_ray* rays, std::uint32_t count, brt_hit* hits, std::uint32_t hit_size,
                         std::uint8_t* found) const = 0;
};

// One plugin material of a scene. Not movable: the services table it hands the plugin
// points at it.
class PluginInstance {
 public:
  PluginInstance(std::shared_ptr<PluginLibrary> library, const std::string& parameters_json,
                 const std::string& base_dir, const std::string& material_name);
  ~PluginInstance();
  PluginInstance(const PluginInstance&) = delete;
  PluginInstance& operator=(const PluginInstance&) = delete;

  // The scene the services' queries trace, from when it is built (null before: they find
  // nothing).
  void serve(const PluginQueries* queries) { queries_ = queries; }

  void bind_mesh(std::uint32_t mesh_id, brt_mesh_view mesh);
  // ABI 1.6: the bytes of per-ray state the plugin keeps (brt_hit.ray_state), 0 for an
  // older plugin.
  std::uint32_t ray_state_size() const { return ray_state_size_; }
  bool accept(const brt_hit& hit) const { return library_->table().accept_hit(instance_, &hit) != 0; }
  // Clears keep[i] for each rejected *hits[i] (ABI 1.6 accept_hits, else one call each).
  void accept(const brt_hit* const* hits, std::uint32_t count, std::int32_t* keep) const;
  void shade(const brt_hit& hit, const float view[3], float radiance[3]) const {
    library_->table().shade(instance_, &hit, view, radiance);
  }
  // ABI 1.7: count hits at once (shade_hits), else one shade call each.
  void shade(const brt_hit* const* hits, std::uint32_t count, const float* views, float* radiance) const;
  // Before every frame (ABI 1.1; nothing for a 1.0 plugin). Const: the host's object is
  // unchanged, the plugin's instance may update itself.
  void begin_frame(brt_frame frame) const;

  // ABI 1.2: does the host path trace this instance (eval, pdf, sample) instead of shade?
  bool surface_model() const { return surface_model_; }
  Rgb eval(const brt_hit& hit, Vec3 wo, Vec3 wi) const;
  double pdf(const brt_hit& hit, Vec3 wo, Vec3 wi) const;
  // A direction, its weight f cos / pdf and its pdf (ABI 1.6 sample_weighted, else sample,
  // eval and pdf); false when the plugin has no direction to give.
  bool sample(const brt_hit& hit, Vec3 wo, double u1, double u2, Vec3& wi, Rgb& weight, double& pdf) const;
  // ABI 1.3: the fraction of its pixel a kept camera hit covers, in (0, 1]; 1 for a plugin
  // without coverage.
  double coverage(const brt_hit& hit) const;
  // Whether accept() must be asked about hits on a bound mesh (1.6 filters_hits; 1.4 and
  // 1.5 accept_needs' BRT_KEEPS_EVERY_HIT); true for an older plugin.
  bool filters_hits(std::uint32_t mesh_id) const;
  // ABI 1.4: the BRT_HIT_* fields accept() reads on a bound mesh; every field for an older
  // plugin.
  std::uint32_t accept_needs(std::uint32_t mesh_id) const;
  // ABI 1.5: the BRT_HIT_* fields shade() and coverage() read on a bound mesh; every field
  // for an older plugin.
  std::uint32_t shade_needs(std::uint32_t mesh_id) const;

 private:
  static void log(void* host, std::int32_t level, const char* message);
  static void occluded(void* host, const brt_ray* rays, std::uint32_t count, std::uint8_t* occluded);
  static void intersect(void* host, const brt_ray* rays, std::uint32_t count, brt_hit* hits, std::uint32_t hit_size,
                        std::uint8_t* found);

  std::shared_ptr<PluginLibrary> library_;
  brt_plugin_instance* instance_ = nullptr;
  std::string material_name_;
  brt_host_services services_{};
  std::atomic<const PluginQueries*> queries_{nullptr};
  bool surface_model_ = false;
  std::uint32_t ray_state_size_ = 0;
  // The optional functions, read once through the version gate (null where the table has none).
  decltype(brt_shading_plugin::coverage) coverage_ = nullptr;
  decltype(brt_shading_plugin::accept_needs) accept_needs_ = nullptr;
  decltype(brt_shading_plugin::shade_needs) shade_needs_ = nullptr;
  decltype(brt_shading_plugin::accept_hits) accept_hits_ = nullptr;
  decltype(brt_shading_plugin::filters_hits) filters_hits_ = nullptr;
  decltype(brt_shading_plugin::sample_weighted) sample_weighted_ = nullptr;
  decltype(brt_shading_plugin::shade_hits) shade_hits_ = nullptr;
  decltype(brt_shading_plugin::begin_frame) begin_frame_ = nullptr;
};

}  // namespace brt
