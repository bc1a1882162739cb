# Benchmarks are built with everything else but run by hand: see README "Benchmarks".
find_package(benchmark REQUIRED)
add_executable(brt_light_bench light_bench.cpp)
target_link_libraries(brt_light_bench PRIVATE brt_compressor benchmark::benchmark)

add_executable(brt_tensor_bench tensor_bench.cpp)
target_link_libraries(brt_tensor_bench PRIVATE brt_compressor)

add_library(brt_bench_baseline STATIC embree_baseline.cpp)
target_include_directories(brt_bench_baseline PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(brt_bench_baseline PUBLIC brt_renderer)

add_executable(brt_render_bench render_bench.cpp)
target_link_libraries(brt_render_bench PRIVATE brt_bench_baseline)
target_compile_definitions(brt_render_bench PRIVATE BRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(brt_ground_truth_bench ground_truth_bench.cpp)
target_link_libraries(brt_ground_truth_bench PRIVATE brt_bench_baseline)
target_compile_definitions(brt_ground_truth_bench PRIVATE BRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(brt_meso_bench meso_bench.cpp)
target_link_libraries(brt_meso_bench PRIVATE brt_compressor)

add_executable(brt_transfer_bench transfer_bench.cpp)
target_link_libraries(brt_transfer_bench PRIVATE brt_compressor)
target_compile_definitions(brt_transfer_bench PRIVATE BRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  BRT_COMPRESS="$<TARGET_FILE:brt-compress>")
add_dependencies(brt_transfer_bench brt-compress)
if(TARGET brt-compress-mpi)
  target_compile_definitions(brt_transfer_bench PRIVATE BRT_COMPRESS_MPI="$<TARGET_FILE:brt-compress-mpi>")
  add_dependencies(brt_transfer_bench brt-compress-mpi)
endif()

add_executable(brt_fps_bench fps_bench.cpp)
target_link_libraries(brt_fps_bench PRIVATE brt_renderer)
target_compile_definitions(brt_fps_bench PRIVATE BRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  BRT_PLUGIN_DIR="$<TARGET_FILE_DIR:brt_shading>")
add_dependencies(brt_fps_bench brt_shading)

add_executable(brt_plugin_load_bench plugin_load_bench.cpp)
target_link_libraries(brt_plugin_load_bench PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(brt_plugin_load_bench PRIVATE BRT_PLUGIN="$<TARGET_FILE:brt_shading>"
  BRT_BASELINE_PLUGIN="$<TARGET_FILE:test_checker>")
add_dependencies(brt_plugin_load_bench brt_shading test_checker)
