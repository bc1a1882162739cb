# brt_renderer: the Embree scene, lights, the path tracer and the plugin host, as a library
# so that tests and benchmarks drive it without the command line.
add_library(brt_renderer STATIC
  bi_scale/ground_truth.cpp
  bi_scale/brt_mode.cpp
  plugin_host/plugin_host.cpp
  render/distribution.cpp
  render/environment_light.cpp
  render/light_set.cpp
  render/render_scene.cpp
  render/path_tracer.cpp
  render/surface_scattering.cpp
  render/pixel_ids.cpp
  compare/reference_errors.cpp
  render/render_loop.cpp
  render/frame_parts.cpp
  render/animation.cpp)
target_include_directories(brt_renderer PUBLIC ${PROJECT_SOURCE_DIR}/plugin/include)
target_link_libraries(brt_renderer PUBLIC brt_scene nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})

add_executable(brt-render main.cpp)
target_link_libraries(brt-render PRIVATE brt_renderer CLI11::CLI11)
