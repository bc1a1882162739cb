cmake_minimum_required(VERSION 3.25)
project(brt VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

add_compile_options(-Wall -Wextra -Wpedantic)
# The newest x86-64 level the machine building brt has: x86-64-v4 (AVX-512) or v3 (AVX2,
# FMA). With SSE2 alone Eigen's float products, the transfer's compression, run at a
# quarter of v4's rate (21 against 84 G multiply-adds/s a core, measured here) and the
# shading loops at half width. An explicit level, not -march=native, so that ccache never
# hands one CPU's objects to another; -DBRT_MARCH=x86-64 builds for any x86-64 CPU.
include(CheckCXXSourceRuns)
foreach(level 4 3)
  check_cxx_source_runs(
    "int main() { __builtin_cpu_init(); return __builtin_cpu_supports(\"x86-64-v${level}\") ? 0 : 1; }"
    BRT_BUILD_MACHINE_HAS_X86_64_V${level})
endforeach()
if(BRT_BUILD_MACHINE_HAS_X86_64_V4)
  set(brt_default_march x86-64-v4)
elseif(BRT_BUILD_MACHINE_HAS_X86_64_V3)
  set(brt_default_march x86-64-v3)
else()
  set(brt_default_march x86-64)
endif()
set(BRT_MARCH ${brt_default_march} CACHE STRING "the -march brt is compiled for (default: the build machine's level)")
add_compile_options(-march=${BRT_MARCH})
# With AVX, GCC 12 warns of "uninitialised" registers inside its own AVX-512 intrinsics
# (their deliberately undefined starting values) and of 32-byte writes in std::swap into
# 8-byte objects: some 2000 false positives from Eigen's products, which bury real warnings.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13 AND NOT BRT_MARCH STREQUAL "x86-64")
  add_compile_options(-Wno-maybe-uninitialized -Wno-stringop-overflow)
endif()
# Nothing reads errno after a math call: without this every std::sqrt carries a branch to a
# library call for negative input, and no loop with a square root is vectorised (camera
# directions, per pixel). Results are unchanged (IEEE square roots are exact either way).
add_compile_options(-fno-math-errno)
# Eigen threads its own matrix products when OpenMP is on, and picks their blocking by the
# thread count: float sums then change with --threads (the transfer's payload differed in a
# million bytes between 1 and 2 threads). Our parallel loops split work in fixed blocks
# instead, so every product runs single-threaded with one blocking at any thread count.
add_compile_definitions(EIGEN_DONT_PARALLELIZE)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(spectra 1.0 REQUIRED CONFIG)  # Lanczos for a few leading eigenpairs of large matrices
find_package(Ceres REQUIRED)
find_package(OpenImageIO REQUIRED)
find_package(FlatBuffers REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(OpenMP REQUIRED)
find_package(embree 3 REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(assimp 5 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Qhull REQUIRED)
# Debian ships OpenVDB's find module (not a config file) in its own folder.
list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)
find_package(OpenVDB REQUIRED)
find_program(FLATC_EXECUTABLE flatc REQUIRED)

enable_testing()

add_subdirectory(schemas)
add_subdirectory(core)
add_subdirectory(compressor)
add_subdirectory(renderer)
add_subdirectory(plugin)
add_subdirectory(viewer)
add_subdirectory(tests)
add_subdirectory(bench)

# cmake --install: the two programs, the brt_shading plugin (lib/brt, where brt-render
# looks next), the ABI header and a package config, so that another host can
# find_package(brt) and link brt::shading_abi (tests/install builds one).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
add_library(brt_shading_abi INTERFACE)
set_target_properties(brt_shading_abi PROPERTIES EXPORT_NAME shading_abi)
target_include_directories(brt_shading_abi INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/plugin/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
install(TARGETS brt-compress brt-render RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(optional brt-compress-mpi brt-view)
  if(TARGET ${optional})
    install(TARGETS ${optional} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endforeach()
install(TARGETS brt_shading LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/brt)
install(FILES plugin/include/brt/shading_plugin.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/brt)
# brt-report beside the tools it drives; its package where the script looks for it.
install(PROGRAMS report/brt-report DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY report/brt_report DESTINATION ${CMAKE_INSTALL_LIBDIR}/brt/python FILES_MATCHING PATTERN "*.py"
  PATTERN "*.json")
# The scene schema, for editors and validators of scene files.
install(FILES schemas/scene.schema.json DESTINATION ${CMAKE_INSTALL_DATADIR}/brt/schemas)
install(TARGETS brt_shading_abi EXPORT brtTargets)
install(EXPORT brtTargets NAMESPACE brt:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/brt)
configure_package_config_file(cmake/brtConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/brtConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/brt PATH_VARS CMAKE_INSTALL_LIBDIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/brtConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/brtConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/brtConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/brt)
