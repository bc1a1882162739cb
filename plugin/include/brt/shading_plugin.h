/* brt shading-plugin ABI: the only contract between brt-render and a shading plugin.
 *
 * Plain C, so that a plugin built by any compiler loads into any host. A plugin exports
 * one symbol, BRT_SHADING_PLUGIN_ENTRY ("brt_shading_plugin_entry"), returning a pointer to
 * a static brt_shading_plugin table. The host refuses a table whose abi_major differs from
 * its own or whose struct_size is smaller than the table it was built against; minor
 * versions only ever append fields, so a newer minor still loads.
 *
 * Threading: create, bind_mesh, begin_frame and destroy are called from one thread
 * before/between/after frames; accept_hit and shade are called concurrently from every
 * render thread and must not modify the instance. accept_hit may be called more than once
 * for the same primitive and ray, so it must be a pure function of its arguments.
 *
 * Versions: 1.0 is the table up to shade; 1.1 appends begin_frame; 1.2 the surface model
 * (surface_model, eval, pdf, sample); 1.3 coverage; 1.4 accept_needs; 1.5 shade_needs. An
 * older plugin (a table of BRT_SHADING_TABLE_SIZE_1_0, _1_1, _1_2, _1_3 or _1_4 bytes) still
 * loads: the host then never reads past its table.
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
#define BRT_SHADING_ABI_MINOR 5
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
} brt_hit;

/* accept_needs (ABI 1.4) and shade_needs (ABI 1.5) flags. */
#define BRT_HIT_POSITION 1u    /* the function reads brt_hit.position */
#define BRT_HIT_NORMAL 2u      /* the function reads brt_hit.normal */
#define BRT_HIT_UV 4u          /* the function reads brt_hit.uv */
#define BRT_KEEPS_EVERY_HIT 8u /* accept_hit keeps every hit on the mesh: it need not be called */

/* What changes between the frames of an animation (ABI 1.1). */
typedef struct brt_frame {
  uint32_t index; /* 0, 1, ... */
  /* The environment's rotation this frame, row-major: a direction d of the environment map
   * arrives from world direction R d. The identity for a scene whose environment is not
   * turned. */
  float environment_rotation[9];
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
} brt_shading_plugin;

/* The sizes of older tables: a 1.0 table ends before begin_frame, a 1.1 table before
 * surface_model, a 1.2 table before coverage, a 1.3 table before accept_needs, a 1.4 table
 * before shade_needs. */
#define BRT_SHADING_TABLE_SIZE_1_0 offsetof(brt_shading_plugin, begin_frame)
#define BRT_SHADING_TABLE_SIZE_1_1 offsetof(brt_shading_plugin, surface_model)
#define BRT_SHADING_TABLE_SIZE_1_2 offsetof(brt_shading_plugin, coverage)
#define BRT_SHADING_TABLE_SIZE_1_3 offsetof(brt_shading_plugin, accept_needs)
#define BRT_SHADING_TABLE_SIZE_1_4 offsetof(brt_shading_plugin, shade_needs)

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
