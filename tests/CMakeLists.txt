find_package(GTest REQUIRED)
include(GoogleTest)

# ctest runs test programs side by side; OpenMP threads that spin while waiting would then
# starve each other (small parallel regions run 1000x slower), so they sleep instead.
set(TEST_ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")
# Test programs are listed when ctest starts (DISCOVERY_MODE PRE_TEST). A listing slower
# than gtest's default 5 s (a program and its libraries loading on a loaded machine) fails
# ctest before any test runs; one run here, beside a long job, failed in the listing. The
# wait is 120 s instead.

# Shared by every test program: quadrature rules, temporary folders, small mesh files, a
# main() that silences progress lines. Tests are grouped by the library they test, one
# program per folder (tests/core: brt_core, tests/image: brt_image, tests/trace:
# brt_trace, tests/scene: brt_scene, tests/compressor, tests/renderer), plus the command
# lines' end-to-end tests (tests/cli) and the report's (tests/report).
add_library(brt_test_support STATIC support/test_main.cpp support/quadrature.cpp support/temp_dir.cpp
  support/synthetic_tensor.cpp support/run_command.cpp support/dfmf_file.cpp support/mesh_files.cpp support/gltf_files.cpp)
target_include_directories(brt_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(brt_test_support PUBLIC brt_core brt_image GTest::gtest)

add_executable(brt_core_tests
  core/gaussian_test.cpp
  core/icosphere_test.cpp
  core/latlong_test.cpp
  core/spherical_harmonics_test.cpp
  core/asset_test.cpp
  core/tensor_test.cpp
  core/metrics_test.cpp
  core/parallel_test.cpp
  core/material_evaluation_test.cpp
  core/bi_scale_surface_test.cpp
  core/sharp_lights_test.cpp
  core/eigen_pairs_test.cpp
  core/large_buffer_test.cpp
  core/huge_page_malloc_test.cpp)
# brt_compressor only for fixtures: materials are made the way brt-compress makes them.
target_link_libraries(brt_core_tests PRIVATE brt_test_support brt_schema_headers brt_compressor)
gtest_discover_tests(brt_core_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120 PROPERTIES ENVIRONMENT ${TEST_ENVIRONMENT})

add_executable(brt_image_tests image/environment_map_test.cpp)
target_link_libraries(brt_image_tests PRIVATE brt_test_support)
gtest_discover_tests(brt_image_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120 PROPERTIES ENVIRONMENT ${TEST_ENVIRONMENT})

add_executable(brt_scene_tests scene/scene_loader_test.cpp scene/example_scenes_test.cpp)
target_link_libraries(brt_scene_tests PRIVATE brt_test_support brt_scene)
target_compile_definitions(brt_scene_tests PRIVATE BRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(brt_scene_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120 PROPERTIES ENVIRONMENT ${TEST_ENVIRONMENT})

add_executable(brt_compressor_tests
  compressor/nnls_test.cpp
  compressor/adaptive_samples_test.cpp
  compressor/light_fit_test.cpp
  compressor/refine_test.cpp
  compressor/sky_model_test.cpp
  compressor/tucker_fit_test.cpp
  compressor/cta_test.cpp
  compressor/kcta_test.cpp
  compressor/meso_test.cpp
  compressor/dataset_test.cpp
  compressor/srbf_projection_test.cpp
  compressor/transfer_test.cpp
  support/whole_object_transfer.cpp
  compressor/vertex_clusters_test.cpp
  compressor/rank_search_test.cpp)
target_link_libraries(brt_compressor_tests PRIVATE brt_test_support brt_compressor brt_renderer)
target_compile_definitions(brt_compressor_tests PRIVATE BRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(brt_compressor_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120 PROPERTIES ENVIRONMENT ${TEST_ENVIRONMENT})

# End-to-end: runs the brt-compress executable as a user would.
add_executable(brt_cli_tests cli/compress_cli_test.cpp)
target_link_libraries(brt_cli_tests PRIVATE brt_test_support brt_schema_headers)
target_compile_definitions(brt_cli_tests PRIVATE BRT_COMPRESS="$<TARGET_FILE:brt-compress>")
add_dependencies(brt_cli_tests brt-compress)
gtest_discover_tests(brt_cli_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120 PROPERTIES ENVIRONMENT ${TEST_ENVIRONMENT})

add_subdirectory(plugins)

add_executable(brt_trace_tests
  trace/bsdf_test.cpp
  trace/geometry_test.cpp
  trace/mesh_import_test.cpp
  trace/shell_mapping_test.cpp)
target_link_libraries(brt_trace_tests PRIVATE brt_test_support brt_trace OpenVDB::openvdb assimp::assimp)
gtest_discover_tests(brt_trace_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120 PROPERTIES ENVIRONMENT ${TEST_ENVIRONMENT})

add_executable(brt_renderer_tests
  renderer/render_helpers.cpp
  renderer/environment_light_test.cpp
  renderer/path_tracer_test.cpp
  renderer/plugin_test.cpp)
target_link_libraries(brt_renderer_tests PRIVATE brt_test_support brt_renderer)
target_compile_definitions(brt_renderer_tests PRIVATE TEST_PLUGIN_DIR="${CMAKE_CURRENT_BINARY_DIR}/plugins"
  BRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(brt_renderer_tests test_checker test_layers test_needs test_bad_abi test_old_abi test_no_entry
  test_abi_1_0 test_abi_1_1 test_abi_1_2 test_abi_1_3 test_abi_1_4 test_abi_1_5 test_abi_1_6 test_abi_1_7)
gtest_discover_tests(brt_renderer_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120 PROPERTIES ENVIRONMENT ${TEST_ENVIRONMENT})

add_executable(brt_render_cli_tests cli/render_cli_test.cpp renderer/render_helpers.cpp)
target_link_libraries(brt_render_cli_tests PRIVATE brt_test_support brt_renderer)
target_compile_definitions(brt_render_cli_tests PRIVATE BRT_RENDER="$<TARGET_FILE:brt-render>"
  TEST_PLUGIN_DIR="${CMAKE_CURRENT_BINARY_DIR}/plugins")
add_dependencies(brt_render_cli_tests brt-render test_checker test_bad_abi test_old_abi test_no_entry)
gtest_discover_tests(brt_render_cli_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120 PROPERTIES ENVIRONMENT ${TEST_ENVIRONMENT})

add_executable(brt_meso_cli_tests cli/meso_cli_test.cpp)
target_link_libraries(brt_meso_cli_tests PRIVATE brt_test_support brt_compressor OpenVDB::openvdb)
target_compile_definitions(brt_meso_cli_tests PRIVATE BRT_COMPRESS="$<TARGET_FILE:brt-compress>")
add_dependencies(brt_meso_cli_tests brt-compress)
gtest_discover_tests(brt_meso_cli_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120 PROPERTIES ENVIRONMENT ${TEST_ENVIRONMENT})

# Seeded mutation fuzzing of every reader (tests/fuzz/reader_fuzz.cpp): a short pass here;
# scripts/fuzz.sh runs 100000 inputs per reader under ASan and UBSan.
add_executable(brt_reader_fuzz fuzz/reader_fuzz.cpp)
target_link_libraries(brt_reader_fuzz PRIVATE brt_test_support brt_compressor brt_renderer ZLIB::ZLIB)
add_test(NAME ReaderFuzz.EveryReaderReadsOrRefuses COMMAND brt_reader_fuzz --iterations 1500)
set_tests_properties(ReaderFuzz.EveryReaderReadsOrRefuses PROPERTIES ENVIRONMENT ${TEST_ENVIRONMENT})
add_test(NAME ReaderFuzz.EveryReportConfigIsReadOrRefused
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/config_fuzz.py --iterations 2000)

# Bi-scale scenes end to end: materials made by brt-compress, rendered by brt-render and
# through the library.
add_executable(brt_ground_truth_tests cli/ground_truth_cli_test.cpp renderer/render_helpers.cpp)
target_link_libraries(brt_ground_truth_tests PRIVATE brt_test_support brt_renderer)
target_compile_definitions(brt_ground_truth_tests PRIVATE BRT_COMPRESS="$<TARGET_FILE:brt-compress>"
  BRT_RENDER="$<TARGET_FILE:brt-render>" BRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(brt_ground_truth_tests brt-compress brt-render)
gtest_discover_tests(brt_ground_truth_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120 PROPERTIES ENVIRONMENT ${TEST_ENVIRONMENT})

add_executable(brt_mesh_cli_tests cli/mesh_cli_test.cpp cli/import_scene_cli_test.cpp)
target_link_libraries(brt_mesh_cli_tests PRIVATE brt_test_support brt_compressor)
target_compile_definitions(brt_mesh_cli_tests PRIVATE BRT_COMPRESS="$<TARGET_FILE:brt-compress>"
  BRT_RENDER="$<TARGET_FILE:brt-render>" BRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(brt_mesh_cli_tests brt-compress brt-render)
gtest_discover_tests(brt_mesh_cli_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120 PROPERTIES ENVIRONMENT ${TEST_ENVIRONMENT})

add_executable(brt_transfer_cli_tests cli/transfer_cli_test.cpp renderer/render_helpers.cpp)
target_link_libraries(brt_transfer_cli_tests PRIVATE brt_test_support brt_renderer)
target_compile_definitions(brt_transfer_cli_tests PRIVATE BRT_COMPRESS="$<TARGET_FILE:brt-compress>")
add_dependencies(brt_transfer_cli_tests brt-compress)
gtest_discover_tests(brt_transfer_cli_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120 PROPERTIES ENVIRONMENT ${TEST_ENVIRONMENT})
# brt-compress-mpi under mpirun (when Open MPI is installed, as scripts/install-deps.sh does).
if(TARGET brt-compress-mpi)
  add_executable(brt_transfer_mpi_tests cli/transfer_mpi_cli_test.cpp)
  target_link_libraries(brt_transfer_mpi_tests PRIVATE brt_test_support brt_trace)
  target_compile_definitions(brt_transfer_mpi_tests PRIVATE BRT_COMPRESS="$<TARGET_FILE:brt-compress>"
    BRT_COMPRESS_MPI="$<TARGET_FILE:brt-compress-mpi>" BRT_RENDER="$<TARGET_FILE:brt-render>"
    BRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(brt_transfer_mpi_tests brt-compress brt-compress-mpi brt-render brt_shading)
  gtest_discover_tests(brt_transfer_mpi_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120 PROPERTIES ENVIRONMENT ${TEST_ENVIRONMENT})
endif()

# brt-render --mode brt: the brt_shading plugin on assets made by brt-compress.
add_executable(brt_brt_mode_tests cli/brt_mode_cli_test.cpp renderer/render_helpers.cpp)
target_link_libraries(brt_brt_mode_tests PRIVATE brt_test_support brt_renderer)
target_compile_definitions(brt_brt_mode_tests PRIVATE BRT_COMPRESS="$<TARGET_FILE:brt-compress>"
  BRT_RENDER="$<TARGET_FILE:brt-render>")
add_dependencies(brt_brt_mode_tests brt-compress brt-render brt_shading)
gtest_discover_tests(brt_brt_mode_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120 PROPERTIES ENVIRONMENT ${TEST_ENVIRONMENT})

# The layering (no core/ file includes compressor/ or renderer/, neither of those the other)
# and the plugin's contract with hosts (no heavy library needed, only the entry exported).
add_test(NAME Architecture.LayersAndThePluginsDependencies
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_layers.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:brt_shading>)

# cmake --install and a tiny host built against the installed package (find_package(brt)).
add_test(NAME Install.ATinyHostBuildsAgainstTheInstalledAbi
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/check_install.sh ${CMAKE_BINARY_DIR})
# pip install ./report: brt-report as a package with an entry point.
add_test(NAME Install.PipInstallsBrtReportWithItsSchema
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/check_pip_install.sh ${PROJECT_SOURCE_DIR}
    $<TARGET_FILE:brt-compress> $<TARGET_FILE:brt-render>)

# The README's code blocks (tests/readme): every shell block run in a scratch copy of the
# checkout, at the sizes its readme-test marker gives; every synopsis against --help; the
# commits its figures name.
foreach(readme_test "ShellBlocks;Readme.EveryShellBlockRunsAsWritten"
                    "Synopses;Readme.EverySynopsisListsExactlyTheProgramsOptions"
                    "FigureTags;Readme.FiguresNameCommitsOfThisRepository")
  list(GET readme_test 0 class)
  list(GET readme_test 1 name)
  add_test(NAME ${name} COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/readme/test_readme.py -v ${class})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT
    "${TEST_ENVIRONMENT};BRT_SOURCE_DIR=${PROJECT_SOURCE_DIR};BRT_BUILD_DIR=${CMAKE_BINARY_DIR}")
endforeach()

# brt-report (report/, Python): the pipeline, its report and index.html, the skip rules.
set(REPORT_TEST_ENVIRONMENT ${TEST_ENVIRONMENT} "BRT_COMPRESS=$<TARGET_FILE:brt-compress>"
  "BRT_RENDER=$<TARGET_FILE:brt-render>")
foreach(report_test
    "test_report.py;ReportPipeline;Report.PlansRunsReusesAndWritesTheReport"
    "test_report.py;ReportConfig;Report.BadConfigsAreRefusedNamingTheKey"
    "test_report.py;AssetEstimates;Report.AssetEstimatesCountTheDatasetsDirections"
    "test_report.py;UnbuiltAssets;Report.ThePlanSaysUnbuiltAssetsAreNotBuiltYet"
    "test_report.py;StabilitySuite;Report.StabilitySuiteStaysWithinItsBounds"
    "test_report.py;InterruptedTransfer;Report.AnInterruptedTransferContinuesFromItsCheckpoint"
    "test_report.py;ReportHardening;Report.NoUserFileIsDestroyedAndNothingIsReusedUnvouched"
    "test_report.py;RegionsScene;Report.AnObjectWithTwoBiScaleMaterialsIsReportedPerMaterial"
    "test_skips.py;SolidMaterials;ReportSkips.CompleteCoverageNeedsNoVotfAndNoOcclusionTests"
    "test_skips.py;LoneConvexObject;ReportSkips.LoneConvexObjectNeedsNoVisibilityRaysOrBounces"
    "test_skips.py;DirectOnlyScene;ReportSkips.DirectOnlySceneNeedsNoBounces"
    "test_skips.py;GreyScene;ReportSkips.GreySceneNeedsOneChannelOfBounces")
  list(GET report_test 0 file)
  list(GET report_test 1 class)
  list(GET report_test 2 name)
  add_test(NAME ${name} COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report/${file} -v ${class})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${REPORT_TEST_ENVIRONMENT}")
endforeach()
if(TARGET brt-compress-mpi)
  add_test(NAME Report.TheTransferRunsThroughTheConfigsMpiLauncher
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report/test_report.py -v MpiLauncher)
  set_tests_properties(Report.TheTransferRunsThroughTheConfigsMpiLauncher PROPERTIES ENVIRONMENT
    "${REPORT_TEST_ENVIRONMENT};BRT_COMPRESS_MPI=$<TARGET_FILE:brt-compress-mpi>")
endif()

# brt-view (built when GLFW and Dear ImGui are there): its camera moves and script reader,
# and headless sessions under Xvfb with Mesa's software OpenGL (xvfb, libgl1-mesa-dri).
if(TARGET brt-view)
  add_executable(brt_viewer_tests viewer/view_state_test.cpp)
  target_link_libraries(brt_viewer_tests PRIVATE brt_test_support brt_viewer)
  gtest_discover_tests(brt_viewer_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120 PROPERTIES ENVIRONMENT ${TEST_ENVIRONMENT})

  find_program(XVFB_RUN xvfb-run)
  if(NOT XVFB_RUN)
    message(FATAL_ERROR "brt-view is built but xvfb-run is missing for its tests: apt-get install xvfb libgl1-mesa-dri "
      "(scripts/install-deps.sh)")
  endif()
  # The window's tests open windows: under xvfb-run, listed and run.
  add_executable(brt_viewer_window_tests viewer/window_test.cpp)
  target_link_libraries(brt_viewer_window_tests PRIVATE brt_test_support brt_viewer_window)
  set_target_properties(brt_viewer_window_tests PROPERTIES CROSSCOMPILING_EMULATOR "${XVFB_RUN};-a")
  gtest_discover_tests(brt_viewer_window_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120 PROPERTIES ENVIRONMENT ${TEST_ENVIRONMENT})

  add_executable(brt_viewer_cli_tests cli/viewer_cli_test.cpp)
  target_link_libraries(brt_viewer_cli_tests PRIVATE brt_test_support)
  target_compile_definitions(brt_viewer_cli_tests PRIVATE BRT_COMPRESS="$<TARGET_FILE:brt-compress>"
    BRT_RENDER="$<TARGET_FILE:brt-render>" BRT_VIEW="$<TARGET_FILE:brt-view>" XVFB_RUN="${XVFB_RUN}"
    BRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(brt_viewer_cli_tests brt-compress brt-render brt-view brt_shading)
  gtest_discover_tests(brt_viewer_cli_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120 PROPERTIES ENVIRONMENT ${TEST_ENVIRONMENT})
endif()
