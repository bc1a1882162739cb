# Shading plugins that prove the ABI end to end (loaded by the renderer tests as NAME.so
# from this folder).
foreach(plugin checker bad_abi old_abi no_entry)
  add_library(test_${plugin} MODULE ${plugin}_plugin.cpp)
  set_target_properties(test_${plugin} PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden)
  target_include_directories(test_${plugin} PRIVATE ${PROJECT_SOURCE_DIR}/plugin/include)
endforeach()
target_link_libraries(test_checker PRIVATE nlohmann_json::nlohmann_json)
