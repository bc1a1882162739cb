#include "renderer/plugin_host/plugin_host.h"

#include <dlfcn.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <iterator>

#include "core/util/error.h"
#include "core/util/progress.h"

namespace brt {

std::string executable_dir() {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : self.parent_path().string();
}

std::vector<std::string> default_plugin_path() {
  const std::filesystem::path dir = executable_dir();
  return {dir.string(), (dir.parent_path() / "lib" / "brt").string()};
}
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

namespace {
// The size of the table of each minor version (the end of that minor's fields).
constexpr std::size_t kTableSize[] = {
    BRT_SHADING_TABLE_SIZE_1_0, BRT_SHADING_TABLE_SIZE_1_1, BRT_SHADING_TABLE_SIZE_1_2, BRT_SHADING_TABLE_SIZE_1_3,
    BRT_SHADING_TABLE_SIZE_1_4, BRT_SHADING_TABLE_SIZE_1_5, BRT_SHADING_TABLE_SIZE_1_6, BRT_SHADING_TABLE_SIZE_1_7};
static_assert(std::size(kTableSize) == BRT_SHADING_ABI_MINOR + 1, "a table size for every minor version");
}  // namespace

bool PluginLibrary::has(int minor) const {
  return minor <= BRT_SHADING_ABI_MINOR && table_->abi_minor >= minor && table_->struct_size >= kTableSize[minor];
}

PluginInstance::PluginInstance(std::shared_ptr<PluginLibrary> library, const std::string& parameters_json,
                               const std::string& base_dir, const std::string& material_name)
    : library_(std::move(library)), material_name_(material_name) {
  const PluginLibrary& l = *library_;
  services_ = {
      sizeof(brt_host_services), BRT_SHADING_ABI_MAJOR, BRT_SHADING_ABI_MINOR, this, &log, &occluded, &intersect};
  char error[1024] = "";
  const auto create_with_host = l.since(6, &brt_shading_plugin::create_with_host);
  instance_ = create_with_host
                  ? create_with_host(parameters_json.c_str(), base_dir.c_str(), &services_, error, sizeof error)
                  : l.table().create(parameters_json.c_str(), base_dir.c_str(), error, sizeof error);
  error[sizeof error - 1] = '\0';
  if (!instance_)
    throw Error("material '" + material_name + "': plugin '" + l.table().name +
                "' refused its parameters: " + (error[0] ? error : "(no message)"));
  const auto surface_model = l.since(2, &brt_shading_plugin::surface_model);
  surface_model_ =
      surface_model && l.table().eval && l.table().pdf && l.table().sample && surface_model(instance_) != 0;
  begin_frame_ = l.since(1, &brt_shading_plugin::begin_frame);
  coverage_ = l.since(3, &brt_shading_plugin::coverage);
  accept_needs_ = l.since(4, &brt_shading_plugin::accept_needs);
  shade_needs_ = l.since(5, &brt_shading_plugin::shade_needs);
  accept_hits_ = l.since(6, &brt_shading_plugin::accept_hits);
  filters_hits_ = l.since(6, &brt_shading_plugin::filters_hits);
  sample_weighted_ = l.since(6, &brt_shading_plugin::sample_weighted);
  shade_hits_ = l.since(7, &brt_shading_plugin::shade_hits);
  ray_state_size_ = l.since(6, &brt_shading_plugin::ray_state_size);
  if (ray_state_size_ > BRT_MAX_RAY_STATE) {
    l.table().destroy(instance_);
    throw Error("plugin '" + std::string(l.table().name) + "' (" + l.path() + "): ray_state_size " +
                std::to_string(ray_state_size_) + " bytes, expected at most " + std::to_string(BRT_MAX_RAY_STATE));
  }
}

void PluginInstance::begin_frame(brt_frame frame) const {
  frame.struct_size = sizeof(brt_frame);
  if (begin_frame_) begin_frame_(instance_, &frame);
}

void PluginInstance::accept(const brt_hit* const* hits, std::uint32_t count, std::int32_t* keep) const {
  if (accept_hits_) return accept_hits_(instance_, hits, count, keep);
  for (std::uint32_t i = 0; i < count; ++i)
    if (library_->table().accept_hit(instance_, hits[i]) == 0) keep[i] = 0;
}

bool PluginInstance::filters_hits(std::uint32_t mesh_id) const {
  if (library_->has(6)) return !filters_hits_ || filters_hits_(instance_, mesh_id) != 0;
  return !accept_needs_ || !(accept_needs_(instance_, mesh_id) & BRT_KEEPS_EVERY_HIT);
}

std::uint32_t PluginInstance::accept_needs(std::uint32_t mesh_id) const {
  return accept_needs_ ? accept_needs_(instance_, mesh_id) & kEveryHitField : kEveryHitField;
}

std::uint32_t PluginInstance::shade_needs(std::uint32_t mesh_id) const {
  return shade_needs_ ? shade_needs_(instance_, mesh_id) & kEveryHitField : kEveryHitField;
}

void PluginInstance::shade(const brt_hit* const* hits, std::uint32_t count, const float* views,
                           float* radiance) const {
  if (shade_hits_) return shade_hits_(instance_, hits, count, views, radiance);
  for (std::uint32_t i = 0; i < count; ++i) shade(*hits[i], views + 3 * i, radiance + 3 * i);
}

double PluginInstance::coverage(const brt_hit& hit) const {
  if (!coverage_) return 1;
  const double c = coverage_(instance_, &hit);
  return c > 0 && c < 1 ? c : 1;  // a plugin's 0 or nonsense: opaque (it kept the hit)
}

PluginInstance::~PluginInstance() {
  if (instance_) library_->table().destroy(instance_);
}

void PluginInstance::bind_mesh(std::uint32_t mesh_id, brt_mesh_view mesh) {
  mesh.struct_size = sizeof(brt_mesh_view);
  char error[1024] = "";
  if (!library_->table().bind_mesh(instance_, mesh_id, &mesh, error, sizeof error)) {
    error[sizeof error - 1] = '\0';
    throw Error("material '" + material_name_ + "': plugin '" + library_->table().name + "' cannot bind object '" +
                mesh.name + "': " + (error[0] ? error : "(no message)"));
  }
}

void PluginInstance::log(void* host, std::int32_t level, const char* message) {
  const auto* self = static_cast<const PluginInstance*>(host);
  Progress::log(std::string(level == BRT_LOG_WARNING ? "warning: " : "") + "plugin '" + self->library_->table().name +
                "' (material '" + self->material_name_ + "'): " + (message ? message : ""));
}

void PluginInstance::occluded(void* host, const brt_ray* rays, std::uint32_t count, std::uint8_t* occluded) {
  const PluginQueries* queries = static_cast<const PluginInstance*>(host)->queries_;
  if (queries) return queries->occluded(rays, count, occluded);
  std::fill_n(occluded, count, std::uint8_t{0});
}

void PluginInstance::intersect(void* host, const brt_ray* rays, std::uint32_t count, brt_hit* hits,
                               std::uint32_t hit_size, std::uint8_t* found) {
  const PluginQueries* queries = static_cast<const PluginInstance*>(host)->queries_;
  if (queries) return queries->intersect(rays, count, hits, hit_size, found);
  std::fill_n(found, count, std::uint8_t{0});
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

bool PluginInstance::sample(const brt_hit& hit, Vec3 wo, double u1, double u2, Vec3& wi, Rgb& weight,
                            double& pdf) const {
  float o[3], i[3] = {0, 0, 0}, w[3] = {0, 0, 0}, p = 0;
  to_floats(wo, o);
  const float f1 = static_cast<float>(u1), f2 = static_cast<float>(u2);
  const bool found = sample_weighted_ ? sample_weighted_(instance_, &hit, o, f1, f2, i, w, &p) != 0
                                      : library_->table().sample(instance_, &hit, o, f1, f2, i, &p) != 0;
  if (!found || !(p > 0)) return false;
  wi = {i[0], i[1], i[2]};
  pdf = p;
  weight = sample_weighted_ ? Rgb{w[0], w[1], w[2]} : (1 / pdf) * eval(hit, wo, wi);
  return true;
}

}  // namespace brt
