// Test plugin built once per minor version of the ABI (TEST_MINOR 0..7, as test_abi_1_N):
// its table is exactly that minor's, and each field past it holds a function that aborts
// (and a ray_state_size the host would refuse), so a host that reads past an older table
// crashes the test. Each function the minor has leaves a mark only the host calling it can
// leave, and a surface of this plugin shades to what those marks say:
//   1.0  accept_hit rejects u < 0.5 (a hole where x < 0); shade gives 1
//   1.1  shade gives 0.1 unless begin_frame was called before
//   1.3  coverage 0.5 for camera rays: over a black background the pixel is 0.5
//   1.4  accept_needs asks for the uv alone
//   1.5  shade_needs asks for nothing
//   1.6  accept_hit rejects everything (the host must call accept_hits, which keeps u >=
//        0.5 and writes the ray's state); shade gives 0.2 unless the state is the one
//        accept_hits wrote for that hit, and each struct must have its struct_size;
//        create_with_host logs a line; with parameter "occlusion", shade asks the host's
//        occluded and intersect services about a ray from the hit up (+y) and gives 0
//        when they agree that it is blocked by object 1 one unit up, 1 when both find it
//        free, and 0.5 when they disagree; with "keeps", filters_hits says the host need
//        not ask (and accept_needs' BRT_KEEPS_EVERY_HIT, ignored in a 1.6 plugin's answer,
//        is set the other way round); sample_weighted gives the weight (0.25, 0.5, 0.75),
//        which sample, eval and pdf (weight 1) cannot.
//   1.7  with parameter "batched", coverage is 1 and shade gives 0.4: only shade_hits,
//        given every hit of a camera packet on the surface at once, gives 1 (with the
//        count of hits it was given at least 2 somewhere in the frame: else 0.6).
// The surface model (1.2) is reported only with parameter "surface".
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "brt/shading_plugin.h"

#ifndef TEST_MINOR
#error "TEST_MINOR must be defined"
#endif

struct brt_plugin_instance {
  bool surface = false, occlusion = false, keeps = false, batched = false;
  const brt_host_services* host = nullptr;
  bool frame_seen = false, structs_sized = true;
};

namespace {

struct RayState {
  uint32_t magic;
  uint32_t triangle;
  float b1, b2;
};
constexpr uint32_t kMagic = 0x1e6u;

bool has(const char* parameters, const char* key) { return std::strstr(parameters, key) != nullptr; }

brt_plugin_instance* make(const char* parameters, const brt_host_services* host) {
  auto* instance = new brt_plugin_instance;
  instance->surface = has(parameters, "\"surface\"");
  instance->occlusion = has(parameters, "\"occlusion\"");
  instance->keeps = has(parameters, "\"keeps\"");
  instance->batched = TEST_MINOR >= 7 && has(parameters, "\"batched\"");
  instance->host = host;
  return instance;
}

brt_plugin_instance* create(const char* parameters, const char*, char*, size_t) { return make(parameters, nullptr); }
brt_plugin_instance* create_with_host(const char* parameters, const char*, const brt_host_services* host, char*,
                                      size_t) {
  brt_plugin_instance* instance = make(parameters, host);
  if (host && host->log) host->log(host->host, BRT_LOG_INFO, "created by a host of ABI 1.6 or later");
  return instance;
}
void destroy(brt_plugin_instance* instance) { delete instance; }
int bind_mesh(brt_plugin_instance* instance, uint32_t, const brt_mesh_view* mesh, char*, size_t) {
  if (TEST_MINOR >= 6 && mesh->struct_size != sizeof(brt_mesh_view)) instance->structs_sized = false;
  return 1;
}
bool kept_half(const brt_hit* hit) { return hit->uv[0] >= 0.5f; }
int accept_hit(const brt_plugin_instance*, const brt_hit* hit) { return TEST_MINOR < 6 && kept_half(hit); }
void accept_hits(const brt_plugin_instance*, const brt_hit* const* hits, uint32_t count, int32_t* keep) {
  for (uint32_t i = 0; i < count; ++i) {
    const brt_hit* h = hits[i];
    if (!kept_half(h) || h->struct_size != sizeof(brt_hit)) {
      keep[i] = 0;
      continue;
    }
    if (h->ray_state)
      *static_cast<RayState*>(h->ray_state) = {kMagic, h->triangle, h->barycentric[0], h->barycentric[1]};
  }
}
bool state_is_the_hits(const brt_hit* hit) {
  const auto* s = static_cast<const RayState*>(hit->ray_state);
  return s && s->magic == kMagic && s->triangle == hit->triangle && s->b1 == hit->barycentric[0] &&
         s->b2 == hit->barycentric[1];
}

// 0 when blocked by object 1 one unit up (both queries agree), 1 when free, 0.5 otherwise.
float upward_light(const brt_plugin_instance* instance, const brt_hit* hit) {
  const brt_ray ray{{hit->position[0], hit->position[1], hit->position[2]}, {0, 1, 0}, 1e-3f, 10.0f};
  uint8_t occluded = 2, found = 2;
  brt_hit up{};
  instance->host->occluded(instance->host->host, &ray, 1, &occluded);
  instance->host->intersect(instance->host->host, &ray, 1, &up, sizeof up, &found);
  if (occluded == 1 && found == 1 && up.mesh_id == 1 && std::fabs(up.distance - 1) < 1e-4f) return 0;
  if (occluded == 0 && found == 0) return 1;
  return 0.5f;
}

void shade(const brt_plugin_instance* instance, const brt_hit* hit, const float*, float radiance[3]) {
  float v = 1;
  if (TEST_MINOR >= 1 && !instance->frame_seen) v = 0.1f;
  if (TEST_MINOR >= 6 && !instance->keeps && !state_is_the_hits(hit)) v = 0.2f;
  if (TEST_MINOR >= 6 && (!instance->structs_sized || hit->struct_size != sizeof(brt_hit))) v = 0.3f;
  if (TEST_MINOR >= 6 && instance->occlusion) v = v == 1 ? upward_light(instance, hit) : v;
  if (instance->batched) v = 0.4f;
  radiance[0] = radiance[1] = radiance[2] = v;
}
// Camera packets are 8 pixels of a row; a surface covering the view gives shade_hits 8.
void shade_hits(const brt_plugin_instance*, const brt_hit* const*, uint32_t count, const float*, float* radiance) {
  for (uint32_t i = 0; i < count; ++i) radiance[3 * i] = radiance[3 * i + 1] = radiance[3 * i + 2] = count >= 2 ? 1 : 0.6f;
}
void begin_frame(brt_plugin_instance* instance, const brt_frame* frame) {
  instance->frame_seen = true;
  if (TEST_MINOR >= 6 && frame->struct_size != sizeof(brt_frame)) instance->structs_sized = false;
}
int surface_model(const brt_plugin_instance* instance) { return instance->surface; }
// A Lambert surface of albedo 1 with cosine sampling about +y: weight 1.
void eval(const brt_plugin_instance*, const brt_hit*, const float*, const float wi[3], float f_cos[3]) {
  f_cos[0] = f_cos[1] = f_cos[2] = static_cast<float>(std::fmax(0.0, wi[1]) / 3.14159265358979);
}
float pdf(const brt_plugin_instance*, const brt_hit*, const float*, const float wi[3]) {
  return static_cast<float>(std::fmax(0.0, wi[1]) / 3.14159265358979);
}
int sample(const brt_plugin_instance*, const brt_hit*, const float*, float u1, float u2, float wi[3], float* p) {
  const float r = std::sqrt(u1), phi = 6.2831853f * u2;
  wi[0] = r * std::cos(phi), wi[1] = std::sqrt(std::fmax(0.0f, 1 - u1)), wi[2] = r * std::sin(phi);
  *p = wi[1] / 3.14159265f;
  return *p > 0;
}
float coverage(const brt_plugin_instance* instance, const brt_hit* hit) {
  return hit->ray_kind == BRT_RAY_CAMERA && !instance->batched ? 0.5f : 1;
}
uint32_t accept_needs(const brt_plugin_instance* instance, uint32_t) {
  return BRT_HIT_UV | (TEST_MINOR >= 6 && !instance->keeps ? BRT_KEEPS_EVERY_HIT : 0u);
}
uint32_t shade_needs(const brt_plugin_instance*, uint32_t) { return TEST_MINOR >= 6 ? BRT_HIT_POSITION : 0; }
int filters_hits(const brt_plugin_instance* instance, uint32_t) { return !instance->keeps; }
int sample_weighted(const brt_plugin_instance* instance, const brt_hit* hit, const float* wo, float u1, float u2,
                    float wi[3], float weight[3], float* p) {
  if (!sample(instance, hit, wo, u1, u2, wi, p)) return 0;
  weight[0] = 0.25f, weight[1] = 0.5f, weight[2] = 0.75f;
  return 1;
}

// What a field past the table calls: a host that reads it is wrong.
[[noreturn]] void past_the_table(const char* field) {
  std::fprintf(stderr, "test_abi_1_%d: the host called %s, past the 1.%d table\n", TEST_MINOR, field, TEST_MINOR);
  std::abort();
}
void poison_begin_frame(brt_plugin_instance*, const brt_frame*) { past_the_table("begin_frame"); }
int poison_surface_model(const brt_plugin_instance*) { past_the_table("surface_model"); }
float poison_coverage(const brt_plugin_instance*, const brt_hit*) { past_the_table("coverage"); }
uint32_t poison_needs(const brt_plugin_instance*, uint32_t) { past_the_table("accept_needs or shade_needs"); }
brt_plugin_instance* poison_create(const char*, const char*, const brt_host_services*, char*, size_t) {
  past_the_table("create_with_host");
}
void poison_accept_hits(const brt_plugin_instance*, const brt_hit* const*, uint32_t, int32_t*) {
  past_the_table("accept_hits");
}
int poison_filters(const brt_plugin_instance*, uint32_t) { past_the_table("filters_hits"); }
int poison_sample_weighted(const brt_plugin_instance*, const brt_hit*, const float*, float, float, float*, float*,
                           float*) {
  past_the_table("sample_weighted");
}
void poison_shade_hits(const brt_plugin_instance*, const brt_hit* const*, uint32_t, const float*, float*) {
  past_the_table("shade_hits");
}

constexpr size_t kSizes[] = {BRT_SHADING_TABLE_SIZE_1_0, BRT_SHADING_TABLE_SIZE_1_1, BRT_SHADING_TABLE_SIZE_1_2,
                             BRT_SHADING_TABLE_SIZE_1_3, BRT_SHADING_TABLE_SIZE_1_4, BRT_SHADING_TABLE_SIZE_1_5,
                             BRT_SHADING_TABLE_SIZE_1_6, BRT_SHADING_TABLE_SIZE_1_7};

brt_shading_plugin make_table() {
  constexpr bool m1 = TEST_MINOR >= 1, m2 = TEST_MINOR >= 2, m3 = TEST_MINOR >= 3, m4 = TEST_MINOR >= 4,
                 m5 = TEST_MINOR >= 5, m6 = TEST_MINOR >= 6, m7 = TEST_MINOR >= 7;
  brt_shading_plugin t{};
  t.struct_size = static_cast<uint32_t>(kSizes[TEST_MINOR]);
  t.abi_major = BRT_SHADING_ABI_MAJOR;
  t.abi_minor = TEST_MINOR;
  t.name = TEST_PLUGIN_NAME;
  t.create = create;
  t.destroy = destroy;
  t.bind_mesh = bind_mesh;
  t.accept_hit = accept_hit;
  t.shade = shade;
  t.begin_frame = m1 ? begin_frame : poison_begin_frame;
  t.surface_model = m2 ? surface_model : poison_surface_model;
  t.eval = eval;  // (the host reads these only with surface_model)
  t.pdf = pdf;
  t.sample = sample;
  t.coverage = m3 ? coverage : poison_coverage;
  t.accept_needs = m4 ? accept_needs : poison_needs;
  t.shade_needs = m5 ? shade_needs : poison_needs;
  t.ray_state_size = m6 ? sizeof(RayState) : 0xFFFFFFFFu;
  t.create_with_host = m6 ? create_with_host : poison_create;
  t.accept_hits = m6 ? accept_hits : poison_accept_hits;
  t.filters_hits = m6 ? filters_hits : poison_filters;
  t.sample_weighted = m6 ? sample_weighted : poison_sample_weighted;
  t.shade_hits = m7 ? shade_hits : poison_shade_hits;
  return t;
}

const brt_shading_plugin table = make_table();

}  // namespace

extern "C" BRT_SHADING_PLUGIN_EXPORT const brt_shading_plugin* brt_shading_plugin_entry(void) { return &table; }
