# brt_core: what all three programs share. No Ceres, no OpenVDB: the plugin links this.
add_library(brt_core STATIC
  util/progress.cpp
  util/interrupt.cpp
  util/crc.cpp
  util/memory_budget.cpp
  util/large_buffer.cpp
  util/huge_page_malloc.cpp
  util/program.cpp
  math/eigen_pairs.cpp
  sphere/fibonacci.cpp
  sphere/icosphere.cpp
  sphere/latlong.cpp
  srbf/gaussian.cpp
  srbf/lobe_set.cpp
  sh/spherical_harmonics.cpp
  tensor/tensor.cpp
  tensor/tensor_ops.cpp
  tensor/npy.cpp
  tensor/clustered_tucker.cpp
  util/atomic_file.cpp
  asset/asset_file.cpp
  asset/lighting_asset.cpp
  asset/tensor_asset.cpp
  asset/material_asset.cpp
  asset/transfer_asset.cpp
  image/metrics.cpp
  image/regions.cpp
  json/json_fields.cpp
  meso/direction_interpolation.cpp
  meso/material_evaluation.cpp
  meso/light_basis.cpp
  meso/light_weight_table.cpp
  meso/votf_field.cpp
  meso/bi_scale_surface.cpp
  runtime/vertex_radiance.cpp
  runtime/sharp_lights.cpp)
target_include_directories(brt_core PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(brt_core PUBLIC BRT_VERSION="${PROJECT_VERSION}")
target_link_libraries(brt_core
  PUBLIC fmt::fmt OpenMP::OpenMP_CXX Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE brt_schema_headers ZLIB::ZLIB Qhull::qhull_r Spectra::Spectra)

# brt_image: image files through OpenImageIO, on their own because OpenImageIO brings about
# 250 shared libraries (OpenCV, ffmpeg, GDAL, OpenVDB): a plugin links brt_core without it.
add_library(brt_image STATIC
  image/image_io.cpp
  image/environment_map.cpp)
target_link_libraries(brt_image PUBLIC brt_core PRIVATE OpenImageIO::OpenImageIO)

# brt_trace: geometry and ray tracing shared by the renderer and the meso-structure
# simulator (Embree, OpenVDB, tinyobjloader, Open Asset Import). The plugin does not link it.
add_library(brt_trace STATIC
  geometry/triangle_mesh.cpp
  geometry/obj_loader.cpp
  geometry/obj_writer.cpp
  geometry/ply_loader.cpp
  geometry/assimp_loader.cpp
  geometry/mesh_io.cpp
  geometry/displacement.cpp
  geometry/vdb_mesh.cpp
  geometry/procedural_meshes.cpp
  meso/tile_geometry.cpp
  meso/shell_mapping.cpp
  trace/bsdf.cpp
  trace/embree_device.cpp)
target_link_libraries(brt_trace
  PUBLIC brt_core brt_image embree
  PRIVATE OpenVDB::openvdb tinyobjloader::tinyobjloader assimp::assimp ZLIB::ZLIB)

# brt_scene: the scene model below both programs: a scene file described (parsed, checked,
# its paths resolved and its inputs listed) and built (meshes read, displaced, transformed;
# tiles meshed and instanced). The renderer and the transfer precompute both use it.
add_library(brt_scene STATIC
  scene/scene_description.cpp
  scene/scene_builder.cpp)
target_link_libraries(brt_scene PUBLIC brt_trace nlohmann_json::nlohmann_json)
