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
  dataset/directions.cpp
  meso/periodic_tracer.cpp
  meso/signed_distance.cpp
  meso/simulate.cpp
  dataset/dataset.cpp
  dataset/image_set_import.cpp
  dataset/dfmf_import.cpp
  dataset/import_command.cpp
  meso/meso_command.cpp
  material/material_command.cpp)
target_link_libraries(brt_compressor PUBLIC brt_core brt_trace Eigen3::Eigen Ceres::ceres CLI11::CLI11
  nlohmann_json::nlohmann_json)

add_executable(brt-compress main.cpp)
target_link_libraries(brt-compress PRIVATE brt_compressor)
