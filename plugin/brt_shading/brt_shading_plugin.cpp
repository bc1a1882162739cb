// The brt_shading plugin's C ABI table (plugin/include/brt/shading_plugin.h): every call
// goes to a ShadingInstance, and every error it throws becomes the ABI's error message.
#include <cstdio>
#include <exception>

#include "plugin/brt_shading/shading_instance.h"

struct brt_plugin_instance {
  brt_plugin_instance(const char* parameters, const char* base_dir, const brt_host_services* host)
      : shading(parameters ? parameters : "", base_dir ? base_dir : "", host) {}
  brt::ShadingInstance shading;
};

static_assert(sizeof(brt::ShadingInstance::KeptHit) <= BRT_MAX_RAY_STATE, "a kept hit fits a ray's state");

namespace {

void set_error(char* error, size_t size, const char* message) {
  if (error && size > 0) std::snprintf(error, size, "%s", message);
}

brt_plugin_instance* create_with_host(const char* parameters, const char* base_dir, const brt_host_services* host,
                                      char* error, size_t error_size) {
  try {
    return new brt_plugin_instance(parameters, base_dir, host);
  } catch (const std::exception& e) {
    set_error(error, error_size, e.what());
    return nullptr;
  }
}

brt_plugin_instance* create(const char* parameters, const char* base_dir, char* error, size_t error_size) {
  return create_with_host(parameters, base_dir, nullptr, error, error_size);
}

void destroy(brt_plugin_instance* instance) { delete instance; }

int bind_mesh(brt_plugin_instance* instance, uint32_t mesh_id, const brt_mesh_view* mesh, char* error,
              size_t error_size) {
  try {
    instance->shading.bind(mesh_id, *mesh);
    return 1;
  } catch (const std::exception& e) {
    set_error(error, error_size, e.what());
    return 0;
  }
}

int accept_hit(const brt_plugin_instance* instance, const brt_hit* hit) { return instance->shading.accept(*hit); }

void accept_hits(const brt_plugin_instance* instance, const brt_hit* const* hits, uint32_t count, int32_t* keep) {
  for (uint32_t i = 0; i < count; ++i)
    if (!instance->shading.accept(*hits[i])) keep[i] = 0;
}

void shade(const brt_plugin_instance* instance, const brt_hit* hit, const float view[3], float radiance[3]) {
  instance->shading.shade(&hit, 1, view, radiance);
}
void shade_hits(const brt_plugin_instance* instance, const brt_hit* const* hits, uint32_t count, const float* views,
                float* radiance) {
  instance->shading.shade(hits, count, views, radiance);
}

void begin_frame(brt_plugin_instance* instance, const brt_frame* frame) { instance->shading.begin_frame(*frame); }

int surface_model(const brt_plugin_instance* instance) { return instance->shading.surface_model(); }

brt::Vec3 vec(const float* v) { return {v[0], v[1], v[2]}; }

void eval(const brt_plugin_instance* instance, const brt_hit* hit, const float wo[3], const float wi[3],
          float f_cos[3]) {
  const brt::Rgb f = instance->shading.eval(*hit, vec(wo), vec(wi));
  f_cos[0] = static_cast<float>(f.r);
  f_cos[1] = static_cast<float>(f.g);
  f_cos[2] = static_cast<float>(f.b);
}

float pdf(const brt_plugin_instance* instance, const brt_hit* hit, const float*, const float wi[3]) {
  return static_cast<float>(instance->shading.pdf(*hit, vec(wi)));
}

int sample(const brt_plugin_instance* instance, const brt_hit* hit, const float*, float u1, float u2, float wi[3],
           float* pdf_out) {
  const brt::Vec3 d = instance->shading.sample(*hit, u1, u2);
  wi[0] = static_cast<float>(d.x);
  wi[1] = static_cast<float>(d.y);
  wi[2] = static_cast<float>(d.z);
  *pdf_out = static_cast<float>(instance->shading.pdf(*hit, d));
  return *pdf_out > 0;
}

// The direction as sample gives it, weighted by eval / pdf of the same float direction
// (what a host calling sample, eval and pdf computes).
int sample_weighted(const brt_plugin_instance* instance, const brt_hit* hit, const float* wo, float u1, float u2,
                    float wi[3], float weight[3], float* pdf_out) {
  if (!sample(instance, hit, wo, u1, u2, wi, pdf_out)) return 0;
  eval(instance, hit, wo, wi, weight);
  for (int c = 0; c < 3; ++c) weight[c] /= *pdf_out;
  return 1;
}

float coverage(const brt_plugin_instance* instance, const brt_hit* hit) {
  return static_cast<float>(instance->shading.coverage(*hit));
}

// It reads no position, normal or uv. BRT_KEEPS_EVERY_HIT is for hosts of 1.4 and 1.5: a
// 1.6 host asks filters_hits.
uint32_t accept_needs(const brt_plugin_instance* instance, uint32_t) {
  return instance->shading.keeps_every_hit() ? BRT_KEEPS_EVERY_HIT : 0;
}

int filters_hits(const brt_plugin_instance* instance, uint32_t) { return !instance->shading.keeps_every_hit(); }

uint32_t shade_needs(const brt_plugin_instance* instance, uint32_t) { return instance->shading.hit_fields(); }

const brt_shading_plugin table = {sizeof(brt_shading_plugin),
                                  BRT_SHADING_ABI_MAJOR,
                                  BRT_SHADING_ABI_MINOR,
                                  "brt_shading",
                                  create,
                                  destroy,
                                  bind_mesh,
                                  accept_hit,
                                  shade,
                                  begin_frame,
                                  surface_model,
                                  eval,
                                  pdf,
                                  sample,
                                  coverage,
                                  accept_needs,
                                  shade_needs,
                                  sizeof(brt::ShadingInstance::KeptHit),
                                  create_with_host,
                                  accept_hits,
                                  filters_hits,
                                  sample_weighted,
                                  shade_hits};

}  // namespace

extern "C" BRT_SHADING_PLUGIN_EXPORT const brt_shading_plugin* brt_shading_plugin_entry(void) { return &table; }
