# Shading plugins that prove the ABI end to end (loaded by the renderer tests as NAME.so
# from this folder).
foreach(plugin checker layers needs bad_abi old_abi no_entry)
  if(plugin MATCHES "_abi$")
    add_library(test_${plugin} MODULE wrong_abi_plugin.cpp)
  else()
    add_library(test_${plugin} MODULE ${plugin}_plugin.cpp)
  endif()
  set_target_properties(test_${plugin} PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden)
  target_include_directories(test_${plugin} PRIVATE ${PROJECT_SOURCE_DIR}/plugin/include)
endforeach()
target_compile_definitions(test_bad_abi PRIVATE TEST_ABI_MAJOR=BRT_SHADING_ABI_MAJOR+1 TEST_ABI_MINOR=0
  TEST_PLUGIN_NAME="test_bad_abi")
target_compile_definitions(test_old_abi PRIVATE TEST_ABI_MAJOR=BRT_SHADING_ABI_MAJOR-1 TEST_ABI_MINOR=9
  TEST_PLUGIN_NAME="test_old_abi")
target_link_libraries(test_checker PRIVATE nlohmann_json::nlohmann_json)
# One plugin per minor version of the ABI, its table exactly that minor's (versioned_plugin.cpp).
foreach(minor RANGE 0 7)
  add_library(test_abi_1_${minor} MODULE versioned_plugin.cpp)
  set_target_properties(test_abi_1_${minor} PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden)
  target_include_directories(test_abi_1_${minor} PRIVATE ${PROJECT_SOURCE_DIR}/plugin/include)
  target_compile_definitions(test_abi_1_${minor} PRIVATE TEST_MINOR=${minor} TEST_PLUGIN_NAME="test_abi_1_${minor}")
endforeach()
