# The brt_shading plugin: links brt_core only (no Ceres, no OpenVDB, no Embree), and sits
# next to brt-render, where the host looks for plugins by default.
add_library(brt_shading MODULE brt_shading/brt_shading_plugin.cpp brt_shading/shading_instance.cpp)
set_target_properties(brt_shading PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/renderer
  CXX_VISIBILITY_PRESET hidden)
target_include_directories(brt_shading PRIVATE ${PROJECT_SOURCE_DIR}/plugin/include)
target_link_libraries(brt_shading PRIVATE brt_core)
