# A host outside brt, built against the installed ABI: find_package(brt) and its header.
cmake_minimum_required(VERSION 3.16)
project(tiny_host LANGUAGES C)
find_package(brt 0.1 REQUIRED)
add_executable(tiny_host tiny_host.c)
target_link_libraries(tiny_host PRIVATE brt::shading_abi ${CMAKE_DL_LIBS})
target_compile_definitions(tiny_host PRIVATE BRT_PLUGIN_DIR="${BRT_PLUGIN_DIR}")
