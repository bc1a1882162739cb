# brt-view: the interactive viewer, built when GLFW, Dear ImGui and OpenGL are there
# (Debian libglfw3-dev, libimgui-dev; scripts/install-deps.sh installs them).
find_package(PkgConfig)
find_package(OpenGL COMPONENTS OpenGL)
if(PKG_CONFIG_FOUND)
  pkg_check_modules(GLFW3 IMPORTED_TARGET glfw3)
  pkg_check_modules(IMGUI IMPORTED_TARGET imgui)
endif()
if(NOT (GLFW3_FOUND AND IMGUI_FOUND AND TARGET OpenGL::OpenGL))
  message(STATUS "brt-view not built: it needs GLFW 3, Dear ImGui and OpenGL (libglfw3-dev libimgui-dev)")
  return()
endif()

# The view's state, script and frames: no window, so the unit tests link them alone.
add_library(brt_viewer STATIC view_state.cpp view_script.cpp frame_source.cpp)
target_link_libraries(brt_viewer PUBLIC brt_renderer)

# The window and what it shows (OpenGL, ImGui): its tests run under Xvfb.
add_library(brt_viewer_window STATIC window.cpp controls_layer.cpp)
target_link_libraries(brt_viewer_window PUBLIC brt_image PkgConfig::IMGUI PkgConfig::GLFW3 OpenGL::OpenGL
  OpenMP::OpenMP_CXX ${CMAKE_DL_LIBS})

add_executable(brt-view main.cpp session.cpp)
target_link_libraries(brt-view PRIVATE brt_viewer brt_viewer_window CLI11::CLI11)
