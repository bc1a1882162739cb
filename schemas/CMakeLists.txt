# The asset schema is compiled to a C++ header at build time; nothing generated is committed.
set(BRT_GENERATED_DIR ${CMAKE_BINARY_DIR}/generated)
add_custom_command(
  OUTPUT ${BRT_GENERATED_DIR}/brt_generated.h
  COMMAND ${FLATC_EXECUTABLE} --cpp --scoped-enums -o ${BRT_GENERATED_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/brt.fbs
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/brt.fbs
  COMMENT "flatc: schemas/brt.fbs")
add_custom_target(brt_schema DEPENDS ${BRT_GENERATED_DIR}/brt_generated.h)
add_library(brt_schema_headers INTERFACE)
add_dependencies(brt_schema_headers brt_schema)
target_include_directories(brt_schema_headers INTERFACE ${BRT_GENERATED_DIR})
target_link_libraries(brt_schema_headers INTERFACE flatbuffers::flatbuffers)
