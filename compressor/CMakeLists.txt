# brt-compress: the offline tool. The library holds everything but main(), for the tests.
add_library(brt_compressor STATIC
  light/nnls.cpp
  light/lobe_weights.cpp
  light/adaptive_samples.cpp
  light/refine.cpp
  light/light_fit.cpp
  light/light_quality.cpp
  light/light_command.cpp
  tensor/tucker_fit.cpp
  tensor/assemble.cpp
  tensor/nsvd.cpp
  tensor/slices.cpp
  tensor/kmeans.cpp
  tensor/cta.cpp
  tensor/slice_coder.cpp
  tensor/compress.cpp
  tensor/model_error.cpp
  tensor/tensor_command.cpp
  sky/sky_model.cpp
  sky/sky_command.cpp
  info/info_command.cpp
  facts/scene_facts_command.cpp
  facts/output_facts.cpp
  dataset/directions.cpp
  meso/periodic_tracer.cpp
  meso/signed_distance.cpp
  meso/simulate.cpp
  dataset/dataset.cpp
  dataset/image_set_import.cpp
  dataset/dfmf_import.cpp
  dataset/import_command.cpp
  meso/meso_command.cpp
  material/material_command.cpp
  mesh/mesh_topology.cpp
  mesh/subdivide.cpp
  mesh/atlas.cpp
  mesh/atlas_quality.cpp
  mesh/mesh_command.cpp
  scene_import/import_scene_command.cpp
  transfer/srbf_projection.cpp
  transfer/transfer_scene.cpp
  transfer/direct_transfer.cpp
  transfer/bounce_transfer.cpp
  transfer/transfer_checkpoint.cpp
  transfer/transfer_stages.cpp
  transfer/vertex_clusters.cpp
  transfer/rank_search.cpp
  transfer/transfer_command.cpp
  distributed/process_group.cpp)
# OpenSubdiv (Loop subdivision): Debian's CMake config also names static and GPU libraries
# it does not ship, so the CPU library is found directly.
find_library(OPENSUBDIV_CPU_LIBRARY osdCPU REQUIRED)
find_path(OPENSUBDIV_INCLUDE_DIR opensubdiv/far/topologyRefiner.h REQUIRED)
target_include_directories(brt_compressor PRIVATE ${OPENSUBDIV_INCLUDE_DIR})
target_link_libraries(brt_compressor PUBLIC brt_core brt_trace brt_scene Eigen3::Eigen Ceres::ceres CLI11::CLI11
  nlohmann_json::nlohmann_json PRIVATE ${OPENSUBDIV_CPU_LIBRARY} ZLIB::ZLIB)

add_executable(brt-compress main.cpp)
target_link_libraries(brt-compress PRIVATE brt_compressor)

# brt-compress-mpi: the same tool, whose `transfer` runs on the processes of an MPI job;
# built when Open MPI is installed (Debian libopenmpi-dev), left out otherwise.
find_package(MPI COMPONENTS CXX)
if(MPI_CXX_FOUND)
  add_executable(brt-compress-mpi main.cpp distributed/mpi_process_group.cpp)
  target_compile_definitions(brt-compress-mpi PRIVATE BRT_MPI)
  target_link_libraries(brt-compress-mpi PRIVATE brt_compressor MPI::MPI_CXX)
endif()
