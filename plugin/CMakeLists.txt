# The brt_shading plugin: links brt_core only (no OpenImageIO, Ceres, OpenVDB or Embree),
# and sits next to brt-render, where the host looks for plugins by default. A third-party
# host loads it cheaply: only the libraries it calls are needed (--as-needed), and only the
# entry point is exported (the version script).
add_library(brt_shading MODULE brt_shading/brt_shading_plugin.cpp brt_shading/shading_instance.cpp)
set_target_properties(brt_shading PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/renderer
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(brt_shading PRIVATE ${PROJECT_SOURCE_DIR}/plugin/include)
target_link_libraries(brt_shading PRIVATE brt_core)
target_link_options(brt_shading PRIVATE -Wl,--as-needed -Wl,--no-undefined
  -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/brt_shading/exports.map)
set_target_properties(brt_shading PROPERTIES LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/brt_shading/exports.map)
