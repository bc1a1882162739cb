/* brt shading-plugin ABI: the only contract between brt-render and a shading plugin.
 *
 * Plain C, so that a plugin built by any compiler loads into any host. A plugin exports
 * one symbol, BRT_SHADING_PLUGIN_ENTRY ("brt_shading_plugin_entry"), returning a pointer to
 * a static brt_shading_plugin table.
 *
 * Versions. A host loads a table whose abi_major is its own, at any minor: minor versions
 * only ever append fields, and a host reads a field only when the table says a minor
 * that has it and is long enough to hold it (struct_size at least that minor's
 * BRT_SHADING_TABLE_SIZE_1_N). So an older plugin loads into a newer host (which never
 * reads past its table), and a newer plugin into an older host (which never reads the
 * fields it does not know). 1.0 is the table up to shade; 1.1 appends begin_frame; 1.2 the
 * surface model (surface_model, eval, pdf, sample); 1.3 coverage; 1.4 accept_needs; 1.5
 * shade_needs; 1.6 per-ray state, create_with_host (the host's services), accept_hits,
 * filters_hits and sample_weighted; 1.7 shade_hits.
 *
 * The structs the host hands a plugin (brt_hit, brt_mesh_view, brt_frame) grow the same
 * way from 1.6 on: their 1.6 fields, struct_size first, come after the 1.0 ones, so an
 * older plugin reads the layout it was built with. A plugin the host made with create (a
 * host older than 1.6) must not read them; one made with create_with_host finds the
 * host's minor in brt_host_services.abi_minor, and each struct's struct_size says which of
 * the later fields it has.
 *
 * Threading: create, create_with_host, bind_mesh, begin_frame and destroy are called from
 * one thread before/between/after frames; accept_hit, accept_hits, shade, coverage, eval,
 * pdf, sample and sample_weighted are called concurrently from every render thread and
 * must not modify the instance (only a ray's own state, 1.6). accept_hit may be called
 * more than once for the same primitive and ray, and for candidates farther than the hit
 * the ray ends on, so its decision must be a pure function of its arguments.
 *
 * Errors: functions that can fail return 0 and write a NUL-terminated message of at most
 * error_size bytes into error; they return 1 on success. */
#ifndef BRT_SHADING_PLUGIN_H
#define BRT_SHADING_PLUGIN_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define BRT_SHADING_ABI_MAJOR 1
#define BRT_SHADING_ABI_MINOR 7
#define BRT_SHADING_PLUGIN_ENTRY "brt_shading_plugin_entry"

/* One plugin instance: a material of the scene. Opaque to the host. */
typedef struct brt_plugin_instance brt_plugin_instance;

/* A triangle mesh in world space, valid only during bind_mesh (copy what you keep).
 * Arrays are tightly packed floats; normals, uvs and tangents are per vertex.
 * tangents holds 4 floats per vertex: the unit tangent along +u (orthogonal to the
 * normal) and the handedness sign, bitangent = sign * cross(normal, tangent).
 * uvs is NULL when the mesh has none (tangents are then an arbitrary orthonormal frame). */
typedef struct brt_mesh_view {
  uint32_t vertex_count;
  uint32_t triangle_count;
  const float* positions;  /* 3 per vertex */
  const float* normals;    /* 3 per vertex, unit length */
  const float* uvs;        /* 2 per vertex, or NULL */
  const float* tangents;   /* 4 per vertex */
  const uint32_t* indices; /* 3 per triangle */
  const char* name;        /* the scene object's name, for messages */
  /* ABI 1.6 (see "Versions" above) */
  uint32_t struct_size; /* sizeof(brt_mesh_view) the host was built with */
} brt_mesh_view;

typedef enum brt_ray_kind {
  BRT_RAY_CAMERA = 0,   /* primary rays from the camera */
  BRT_RAY_INDIRECT = 1, /* path continuations after a bounce */
  BRT_RAY_SHADOW = 2    /* visibility tests towards a light */
} brt_ray_kind;

/* A candidate or final hit on a bound mesh, in world space. */
typedef struct brt_hit {
  uint32_t mesh_id;     /* the id bind_mesh received */
  uint32_t triangle;    /* index into the mesh's triangles */
  float barycentric[2]; /* b1, b2: p = (1-b1-b2) v0 + b1 v1 + b2 v2 */
  float position[3];
  float normal[3];        /* interpolated shading normal, unit, not flipped */
  float uv[2];            /* interpolated; 0 when the mesh has no uvs */
  float ray_direction[3]; /* unit, pointing along the ray (away from its origin) */
  float distance;         /* along the ray; for a camera ray the host continued behind a partly
                           * covering surface (ABI 1.3), from the camera */
  int32_t ray_kind;       /* brt_ray_kind */
  /* ABI 1.6 (see "Versions" above) */
  uint32_t struct_size; /* sizeof(brt_hit) the host was built with */
  /* The ray's own ray_state_size bytes, owned by the host (NULL when the plugin asked for
   * none, and in hits of the host's intersect service): for one ray the same memory in
   * every accept_hit(s) call and in the shade, coverage, eval, pdf and sample calls on the
   * hit it ends on; undefined until the plugin writes it. What the last accept that kept a
   * candidate wrote is the state of the hit the ray ends on (a kept candidate ends the
   * ray unless a nearer one is kept after it). */
  void* ray_state;
} brt_hit;

/* The brt_hit fields accept_needs (ABI 1.4) and shade_needs (ABI 1.5) declare read. */
#define BRT_HIT_POSITION 1u /* the function reads brt_hit.position */
#define BRT_HIT_NORMAL 2u   /* the function reads brt_hit.normal */
#define BRT_HIT_UV 4u       /* the function reads brt_hit.uv */
/* Plugins of ABI 1.4 and 1.5 only: in accept_needs' answer, accept_hit keeps every hit on
 * the mesh (it need not be called). From 1.6 on filters_hits says so and accept_needs
 * answers only fields: the host ignores this bit in a 1.6 plugin's answer. */
#define BRT_KEEPS_EVERY_HIT 8u

/* A ray for the host's queries (ABI 1.6): world space, direction unit, the segment
 * (t_min, t_max) along it. */
typedef struct brt_ray {
  float origin[3];
  float direction[3];
  float t_min, t_max;
} brt_ray;

/* brt_host_services.log levels */
#define BRT_LOG_INFO 0
#define BRT_LOG_WARNING 1

/* What the host offers a plugin it creates with create_with_host (ABI 1.6). Valid until
 * destroy. The queries trace the host's whole scene (every plugin's accept_hit included,
 * this one's too) and may be called concurrently from render threads and from
 * begin_frame; before the host's first begin_frame (while it is still building its scene)
 * they find nothing. */
typedef struct brt_host_services {
  uint32_t struct_size;          /* sizeof(brt_host_services) the host was built with */
  uint16_t abi_major, abi_minor; /* the host's ABI */
  void* host;                    /* passed back to every function */
  /* A message for the host's log (brt-render: its standard error, above the progress
   * line), naming the plugin. */
  void (*log)(void* host, int32_t level, const char* message);
  /* occluded[i] = 1 when something blocks rays[i] within its segment, else 0 (shadow rays). */
  void (*occluded)(void* host, const brt_ray* rays, uint32_t count, uint8_t* occluded);
  /* found[i] = 1 and hits[i] the nearest hit within rays[i]'s segment (an indirect ray),
   * else 0. hit_size: the plugin's sizeof(brt_hit), the stride of hits; the host writes
   * no more of each. A hit's mesh_id is the scene object's index (the id bind_mesh gave
   * for the meshes bound to a plugin), every field filled. */
  void (*intersect)(void* host, const brt_ray* rays, uint32_t count, brt_hit* hits, uint32_t hit_size, uint8_t* found);
} brt_host_services;

/* What changes between the frames of an animation (ABI 1.1). */
typedef struct brt_frame {
  uint32_t index; /* 0, 1, ... */
  /* The environment's rotation this frame, row-major: a direction d of the environment map
   * arrives from world direction R d. The identity for a scene whose environment is not
   * turned. */
  float environment_rotation[9];
  /* ABI 1.6 (see "Versions" above) */
  uint32_t struct_size; /* sizeof(brt_frame) the host was built with */
} brt_frame;

typedef struct brt_shading_plugin {
  uint32_t struct_size; /* sizeof(brt_shading_plugin) the plugin was built with */
  uint16_t abi_major;   /* BRT_SHADING_ABI_MAJOR */
  uint16_t abi_minor;   /* BRT_SHADING_ABI_MINOR */
  const char* name;     /* for messages */

  /* parameters_json: the material's "parameters" object as JSON text. base_dir: the folder
   * of the scene file, for resolving relative paths. Returns NULL on failure. */
  brt_plugin_instance* (*create)(const char* parameters_json, const char* base_dir, char* error, size_t error_size);
  void (*destroy)(brt_plugin_instance* instance);

  /* Called once per scene object that uses this instance, before rendering. */
  int (*bind_mesh)(brt_plugin_instance* instance, uint32_t mesh_id, const brt_mesh_view* mesh, char* error,
                   size_t error_size);

  /* 1 keeps the hit, 0 rejects it (the ray continues as if the surface were not there).
   * Called for camera, indirect and shadow rays alike. */
  int (*accept_hit)(const brt_plugin_instance* instance, const brt_hit* hit);

  /* Outgoing radiance towards view_direction (unit, from the surface to the viewer), RGB.
   * The path ends at a plugin surface: the plugin does its own lighting. */
  void (*shade)(const brt_plugin_instance* instance, const brt_hit* hit, const float view_direction[3],
                float radiance[3]);

  /* ABI 1.1. Called before every frame, the first included, after bind_mesh; may update the
   * instance (e.g. relight for the frame's environment). NULL: nothing changes per frame. */
  void (*begin_frame)(brt_plugin_instance* instance, const brt_frame* frame);

  /* ABI 1.2: the plugin as a surface model inside the host's path tracer. surface_model
   * returns 1 when the host should path trace this instance's surfaces with eval, pdf and
   * sample (next-event estimation and MIS as for its own materials) instead of calling
   * shade; 0 (or a NULL surface_model) keeps shade. Directions are world-space unit
   * vectors pointing away from the hit: wo towards the viewer, wi towards the light; wi
   * may lie on either side of the surface (the far side's is light through it: 0 where
   * nothing passes, and sample may pick it). */
  int (*surface_model)(const brt_plugin_instance* instance);
  /* The reflected radiance per unit irradiance, f(wo, wi) cos(theta_i), RGB. */
  void (*eval)(const brt_plugin_instance* instance, const brt_hit* hit, const float wo[3], const float wi[3],
               float f_cos[3]);
  /* The solid-angle density with which sample picks wi. */
  float (*pdf)(const brt_plugin_instance* instance, const brt_hit* hit, const float wo[3], const float wi[3]);
  /* Picks wi from two uniform numbers in [0, 1); returns 0 when there is none. */
  int (*sample)(const brt_plugin_instance* instance, const brt_hit* hit, const float wo[3], float u1, float u2,
                float wi[3], float* pdf);

  /* ABI 1.3: visibility anti-aliasing. The fraction in (0, 1] of its pixel that a kept
   * camera-ray hit covers; the host adds coverage * shade and traces the rest of the pixel
   * on behind the surface (as a camera ray). NULL, or 1, for an opaque hit. */
  float (*coverage)(const brt_plugin_instance* instance, const brt_hit* hit);

  /* ABI 1.4: what accept_hit needs on a bound mesh (asked once, after bind_mesh), so the
   * host does no work for nothing: BRT_KEEPS_EVERY_HIT, and the host never calls accept_hit
   * for that mesh; else the mask of the brt_hit fields among position, normal and uv that
   * accept_hit reads (BRT_HIT_*): the host leaves the others 0 in the hits it filters (the
   * hits given to shade, eval, pdf, sample and coverage have the fields shade_needs asks
   * for). NULL: every field, every hit. */
  uint32_t (*accept_needs)(const brt_plugin_instance* instance, uint32_t mesh_id);

  /* ABI 1.5: the mask of the brt_hit fields among position, normal and uv (BRT_HIT_*) that
   * shade and coverage read on a bound mesh (asked once, after bind_mesh): the host may
   * leave the others 0 in the hits it gives them, and then skips the vertex loads that fill
   * them (a camera ray's hit on a surface that shades itself is most of a frame's hits).
   * eval, pdf and sample always get every field. NULL: every field. */
  uint32_t (*shade_needs)(const brt_plugin_instance* instance, uint32_t mesh_id);

  /* ABI 1.6. The bytes of state the host keeps per ray for the plugin (brt_hit.ray_state),
   * at most BRT_MAX_RAY_STATE: what accept found for a hit, for shade to reuse. 0: none. */
  uint32_t ray_state_size;
  /* create, with the host's services (NULL if the host offers none): a 1.6 host calls this
   * instead of create when it is not NULL. */
  brt_plugin_instance* (*create_with_host)(const char* parameters_json, const char* base_dir,
                                           const brt_host_services* host, char* error, size_t error_size);
  /* accept_hit for count candidates at once (Embree's filters are N-wide): keep[i] is 1 on
   * entry; set it to 0 to reject *hits[i]. The hits may be of different rays (pointers, so
   * that a later, longer brt_hit changes no stride). NULL: the host calls accept_hit per
   * candidate. */
  void (*accept_hits)(const brt_plugin_instance* instance, const brt_hit* const* hits, uint32_t count, int32_t* keep);
  /* 0 when accept_hit keeps every hit on a bound mesh (asked once, after bind_mesh): the
   * host then never asks about it. NULL: every mesh is filtered. */
  int (*filters_hits)(const brt_plugin_instance* instance, uint32_t mesh_id);
  /* sample, eval and pdf in one call for a surface model: picks wi as sample does and
   * gives its weight f(wo, wi) cos(theta_i) / pdf(wi) (RGB) and pdf. Returns 0 when there
   * is none. NULL: the host calls sample, eval and pdf. */
  int (*sample_weighted)(const brt_plugin_instance* instance, const brt_hit* hit, const float wo[3], float u1, float u2,
                         float wi[3], float weight[3], float* pdf);

  /* ABI 1.7. shade for count hits at once: radiance + 3 i for *hits[i] seen from views + 3 i.
   * The host gives it the camera rays of a packet (neighbouring pixels) that end on this
   * instance's surfaces, so that the plugin can ask its occluded service about all their
   * shadow rays in one call, which the host traces as packets. NULL: the host calls shade
   * per hit. */
  void (*shade_hits)(const brt_plugin_instance* instance, const brt_hit* const* hits, uint32_t count,
                     const float* views, float* radiance);
} brt_shading_plugin;

#define BRT_MAX_RAY_STATE 256u

/* The size of the table of each minor version: a 1.0 table ends before begin_frame, a 1.1
 * table before surface_model, a 1.2 table before coverage, a 1.3 table before
 * accept_needs, a 1.4 table before shade_needs, a 1.5 table before ray_state_size, a 1.6
 * table before shade_hits. */
#define BRT_SHADING_TABLE_SIZE_1_0 offsetof(brt_shading_plugin, begin_frame)
#define BRT_SHADING_TABLE_SIZE_1_1 offsetof(brt_shading_plugin, surface_model)
#define BRT_SHADING_TABLE_SIZE_1_2 offsetof(brt_shading_plugin, coverage)
#define BRT_SHADING_TABLE_SIZE_1_3 offsetof(brt_shading_plugin, accept_needs)
#define BRT_SHADING_TABLE_SIZE_1_4 offsetof(brt_shading_plugin, shade_needs)
#define BRT_SHADING_TABLE_SIZE_1_5 offsetof(brt_shading_plugin, ray_state_size)
#define BRT_SHADING_TABLE_SIZE_1_6 offsetof(brt_shading_plugin, shade_hits)
#define BRT_SHADING_TABLE_SIZE_1_7 sizeof(brt_shading_plugin)

/* The entry symbol every plugin exports:
 *   BRT_SHADING_PLUGIN_EXPORT const brt_shading_plugin* brt_shading_plugin_entry(void); */
typedef const brt_shading_plugin* (*brt_shading_plugin_entry_fn)(void);

#if defined(__GNUC__)
#define BRT_SHADING_PLUGIN_EXPORT __attribute__((visibility("default")))
#else
#define BRT_SHADING_PLUGIN_EXPORT
#endif

#ifdef __cplusplus
}
#endif

#endif /* BRT_SHADING_PLUGIN_H */
