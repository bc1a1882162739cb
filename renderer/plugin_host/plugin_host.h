#pragma once
// Loading shading plugins (plugin/include/brt/shading_plugin.h) and holding their
// instances. Every failure — file not found, dlopen or dlsym failure (dlerror() quoted
// verbatim), ABI mismatch, or the plugin's own error — is a brt::Error; never a crash.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "brt/shading_plugin.h"
#include "core/math/vec3.h"

namespace brt {

// The optional brt_hit fields a plugin may declare it reads (ABI 1.4 and 1.5): all of them
// for a plugin that declares nothing.
constexpr std::uint32_t kEveryHitField = BRT_HIT_POSITION | BRT_HIT_NORMAL | BRT_HIT_UV;

class PluginLibrary {
 public:
  // `name` is looked up as NAME.so in each folder of `search_path` in order; a name that
  // contains '/' is used as a path.
  static std::shared_ptr<PluginLibrary> load(const std::string& name, const std::vector<std::string>& search_path);
  ~PluginLibrary();
  PluginLibrary(const PluginLibrary&) = delete;
  PluginLibrary& operator=(const PluginLibrary&) = delete;

  const brt_shading_plugin& table() const { return *table_; }
  // The 1.1 begin_frame of the table, or null (a 1.0 plugin, or none given).
  using FrameFunction = void (*)(brt_plugin_instance*, const brt_frame*);
  FrameFunction begin_frame() const;
  // Whether the table has the 1.2 surface-model functions.
  bool has_surface_model() const;
  // The 1.3 coverage of the table, or null.
  using CoverageFunction = float (*)(const brt_plugin_instance*, const brt_hit*);
  CoverageFunction coverage() const;
  // The 1.4 accept_needs of the table, or null.
  using NeedsFunction = std::uint32_t (*)(const brt_plugin_instance*, std::uint32_t);
  NeedsFunction accept_needs() const;
  // The 1.5 shade_needs of the table, or null.
  NeedsFunction shade_needs() const;
  const std::string& path() const { return path_; }

 private:
  PluginLibrary(void* handle, const brt_shading_plugin* table, std::string path)
      : handle_(handle), table_(table), path_(std::move(path)) {}
  void* handle_;
  const brt_shading_plugin* table_;
  std::string path_;
};

// One plugin material of a scene.
class PluginInstance {
 public:
  PluginInstance(std::shared_ptr<PluginLibrary> library, const std::string& parameters_json,
                 const std::string& base_dir, const std::string& material_name);
  ~PluginInstance();
  PluginInstance(const PluginInstance&) = delete;
  PluginInstance& operator=(const PluginInstance&) = delete;

  void bind_mesh(std::uint32_t mesh_id, const brt_mesh_view& mesh);
  bool accept(const brt_hit& hit) const { return library_->table().accept_hit(instance_, &hit) != 0; }
  void shade(const brt_hit& hit, const float view[3], float radiance[3]) const {
    library_->table().shade(instance_, &hit, view, radiance);
  }
  // Before every frame (ABI 1.1; nothing for a 1.0 plugin). Const: the host's object is
  // unchanged, the plugin's instance may update itself.
  void begin_frame(const brt_frame& frame) const;

  // ABI 1.2: does the host path trace this instance (eval, pdf, sample) instead of shade?
  bool surface_model() const { return surface_model_; }
  Rgb eval(const brt_hit& hit, Vec3 wo, Vec3 wi) const;
  double pdf(const brt_hit& hit, Vec3 wo, Vec3 wi) const;
  // false when the plugin has no direction to give.
  bool sample(const brt_hit& hit, Vec3 wo, double u1, double u2, Vec3& wi, double& pdf) const;
  // ABI 1.3: the fraction of its pixel a kept camera hit covers, in (0, 1]; 1 for a plugin
  // without coverage.
  double coverage(const brt_hit& hit) const;
  // ABI 1.4: what accept() needs on a bound mesh (BRT_KEEPS_EVERY_HIT, or the BRT_HIT_*
  // fields it reads); every field for an older plugin.
  std::uint32_t accept_needs(std::uint32_t mesh_id) const;
  // ABI 1.5: the BRT_HIT_* fields shade() and coverage() read on a bound mesh; every field
  // for an older plugin.
  std::uint32_t shade_needs(std::uint32_t mesh_id) const;

 private:
  std::shared_ptr<PluginLibrary> library_;
  brt_plugin_instance* instance_ = nullptr;
  std::string material_name_;
  bool surface_model_ = false;
  PluginLibrary::CoverageFunction coverage_ = nullptr;
  PluginLibrary::NeedsFunction accept_needs_ = nullptr, shade_needs_ = nullptr;
};

}  // namespace brt
