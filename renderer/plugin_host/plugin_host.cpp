#include "renderer/plugin_host/plugin_host.h"

#include <dlfcn.h>

#include <cctype>
#include <filesystem>

#include "core/util/error.h"

namespace brt {
namespace {

// Plugins are looked up by bare name in the plugin folders only: a scene file is data a
// user may have downloaded, and dlopen runs a library's constructors, so a path in a scene
// ("/tmp/x/evil.so", "../lib/x") must never reach it.
bool is_bare_name(const std::string& name) {
  if (name.empty() || name.size() > 128 || name[0] == '.' || name[0] == '-') return false;
  for (const char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) return false;
  return name.find("..") == std::string::npos;
}

std::string find_plugin(const std::string& name, const std::vector<std::string>& search_path) {
  if (!is_bare_name(name))
    throw Error("plugin '" + name +
                "': expected a bare name (letters, digits, '_', '-', '.'; no '/', '\\' or '..'): plugins are loaded "
                "only from the plugin folders (--plugin-path, next to brt-render, ../lib/brt), never by path");
  std::string looked;
  for (const std::string& dir : search_path) {
    const std::filesystem::path candidate = std::filesystem::path(dir) / (name + ".so");
    if (std::filesystem::is_regular_file(candidate)) return candidate.string();
    looked += (looked.empty() ? "" : ", ") + dir;
  }
  throw Error("plugin '" + name + "' not found: looked for " + name + ".so in " +
              (looked.empty() ? "(no folders)" : looked) + " (set --plugin-path)");
}

}  // namespace

std::shared_ptr<PluginLibrary> PluginLibrary::load(const std::string& name,
                                                   const std::vector<std::string>& search_path) {
  const std::string path = find_plugin(name, search_path);
  dlerror();
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) throw Error("plugin '" + name + "': cannot load " + path + ": " + dlerror());
  auto entry = reinterpret_cast<brt_shading_plugin_entry_fn>(dlsym(handle, BRT_SHADING_PLUGIN_ENTRY));
  if (!entry) {
    const std::string message = dlerror();
    dlclose(handle);
    throw Error("plugin '" + name + "' (" + path + "): no entry symbol " + BRT_SHADING_PLUGIN_ENTRY + ": " + message);
  }
  const brt_shading_plugin* table = entry();
  auto refuse = [&](const std::string& why) {
    dlclose(handle);
    throw Error("plugin '" + name + "' (" + path + "): " + why);
  };
  if (!table) refuse("entry returned no function table");
  if (table->abi_major != BRT_SHADING_ABI_MAJOR)
    refuse("built for shading ABI " + std::to_string(table->abi_major) + "." + std::to_string(table->abi_minor) +
           ", this brt-render speaks ABI " + std::to_string(BRT_SHADING_ABI_MAJOR) + "." +
           std::to_string(BRT_SHADING_ABI_MINOR) + " (major versions must match)");
  if (table->struct_size < BRT_SHADING_TABLE_SIZE_1_0)
    refuse("function table is " + std::to_string(table->struct_size) + " bytes, expected at least " +
           std::to_string(BRT_SHADING_TABLE_SIZE_1_0) + " (ABI 1.0)");
  if (!table->name || !table->create || !table->destroy || !table->bind_mesh || !table->accept_hit || !table->shade)
    refuse("function table has a null entry");
  return std::shared_ptr<PluginLibrary>(new PluginLibrary(handle, table, path));
}

PluginLibrary::~PluginLibrary() { dlclose(handle_); }

PluginLibrary::FrameFunction PluginLibrary::begin_frame() const {
  // A table older than 1.1 is shorter: its begin_frame field is not there to read.
  if (table_->abi_minor < 1 || table_->struct_size < BRT_SHADING_TABLE_SIZE_1_1) return nullptr;
  return table_->begin_frame;
}

bool PluginLibrary::has_surface_model() const {
  const brt_shading_plugin& t = *table_;
  return t.abi_minor >= 2 && t.struct_size >= BRT_SHADING_TABLE_SIZE_1_2 && t.surface_model && t.eval && t.pdf &&
         t.sample;
}

PluginLibrary::CoverageFunction PluginLibrary::coverage() const {
  if (table_->abi_minor < 3 || table_->struct_size < BRT_SHADING_TABLE_SIZE_1_3) return nullptr;
  return table_->coverage;
}

PluginLibrary::NeedsFunction PluginLibrary::accept_needs() const {
  if (table_->abi_minor < 4 || table_->struct_size < BRT_SHADING_TABLE_SIZE_1_4) return nullptr;
  return table_->accept_needs;
}

PluginLibrary::NeedsFunction PluginLibrary::shade_needs() const {
  if (table_->abi_minor < 5 || table_->struct_size < sizeof(brt_shading_plugin)) return nullptr;
  return table_->shade_needs;
}

void PluginInstance::begin_frame(const brt_frame& frame) const {
  if (const PluginLibrary::FrameFunction f = library_->begin_frame()) f(instance_, &frame);
}

PluginInstance::PluginInstance(std::shared_ptr<PluginLibrary> library, const std::string& parameters_json,
                               const std::string& base_dir, const std::string& material_name)
    : library_(std::move(library)), material_name_(material_name) {
  char error[1024] = "";
  instance_ = library_->table().create(parameters_json.c_str(), base_dir.c_str(), error, sizeof error);
  error[sizeof error - 1] = '\0';
  if (!instance_)
    throw Error("material '" + material_name + "': plugin '" + library_->table().name +
                "' refused its parameters: " + (error[0] ? error : "(no message)"));
  surface_model_ = library_->has_surface_model() && library_->table().surface_model(instance_) != 0;
  coverage_ = library_->coverage();
  accept_needs_ = library_->accept_needs();
  shade_needs_ = library_->shade_needs();
}

std::uint32_t PluginInstance::accept_needs(std::uint32_t mesh_id) const {
  return accept_needs_ ? accept_needs_(instance_, mesh_id) : kEveryHitField;
}

std::uint32_t PluginInstance::shade_needs(std::uint32_t mesh_id) const {
  return shade_needs_ ? shade_needs_(instance_, mesh_id) : kEveryHitField;
}

double PluginInstance::coverage(const brt_hit& hit) const {
  if (!coverage_) return 1;
  const double c = coverage_(instance_, &hit);
  return c > 0 && c < 1 ? c : 1;  // a plugin's 0 or nonsense: opaque (it kept the hit)
}

PluginInstance::~PluginInstance() {
  if (instance_) library_->table().destroy(instance_);
}

void PluginInstance::bind_mesh(std::uint32_t mesh_id, const brt_mesh_view& mesh) {
  char error[1024] = "";
  if (!library_->table().bind_mesh(instance_, mesh_id, &mesh, error, sizeof error)) {
    error[sizeof error - 1] = '\0';
    throw Error("material '" + material_name_ + "': plugin '" + library_->table().name + "' cannot bind object '" +
                mesh.name + "': " + (error[0] ? error : "(no message)"));
  }
}

namespace {
void to_floats(Vec3 v, float* out) {
  out[0] = static_cast<float>(v.x);
  out[1] = static_cast<float>(v.y);
  out[2] = static_cast<float>(v.z);
}
}  // namespace

Rgb PluginInstance::eval(const brt_hit& hit, Vec3 wo, Vec3 wi) const {
  float o[3], i[3], f[3] = {0, 0, 0};
  to_floats(wo, o);
  to_floats(wi, i);
  library_->table().eval(instance_, &hit, o, i, f);
  return {f[0], f[1], f[2]};
}

double PluginInstance::pdf(const brt_hit& hit, Vec3 wo, Vec3 wi) const {
  float o[3], i[3];
  to_floats(wo, o);
  to_floats(wi, i);
  return library_->table().pdf(instance_, &hit, o, i);
}

bool PluginInstance::sample(const brt_hit& hit, Vec3 wo, double u1, double u2, Vec3& wi, double& pdf) const {
  float o[3], i[3] = {0, 0, 0}, p = 0;
  to_floats(wo, o);
  if (!library_->table().sample(instance_, &hit, o, static_cast<float>(u1), static_cast<float>(u2), i, &p))
    return false;
  wi = {i[0], i[1], i[2]};
  pdf = p;
  return p > 0;
}

}  // namespace brt
