add_subdirectory(fuzz)

find_package(GTest REQUIRED)
find_package(DCMTK REQUIRED CONFIG)
find_package(ZLIB REQUIRED)
find_package(nlohmann_json REQUIRED)
include(GoogleTest)

# One test executable per room (tests/ mirrors libs/, io/, apps/, gui/); cases are discovered, so
# ctest lists each one. SANITIZE: the readers' and the caster's tests and the in-process
# robustness corpus, which .ci/run also runs in the clang ASan+UBSan tree (label `sanitize`, built
# by the target sanitize_tests; docs/robustness.md). The tests that run the rvx executable are not
# among them: rvx links the benches' library, whose sanitizer build (ITK, VTK, Embree code) costs
# more than the CI budget leaves.
set_property(GLOBAL PROPERTY RVX_SANITIZE_TESTS "")
function(rvx_test name)
  cmake_parse_arguments(T "SANITIZE" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} rvx_test_support GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE RVX_RVX_EXE="$<TARGET_FILE:rvx>")
  set(labels "")
  if(T_SANITIZE)
    set(labels sanitize)
    set_property(GLOBAL APPEND PROPERTY RVX_SANITIZE_TESTS ${name})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS "${labels}")
endfunction()

# Golden-image comparison and other helpers shared by the test executables.
add_library(rvx_test_support STATIC test_support.h test_support.cpp)
target_link_libraries(rvx_test_support PUBLIC rvx_io rvx_render GTest::gtest)
target_include_directories(rvx_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(rvx_test_support PUBLIC RVX_TESTDATA_DIR="${PROJECT_SOURCE_DIR}/testdata")

# The rvx executable run from a shell, its output captured: shared by the CLI process tests.
add_library(rvx_run_support STATIC apps/rvx_run.h apps/rvx_run.cpp)
target_link_libraries(rvx_run_support PUBLIC rvx_test_support GTest::gtest)
target_include_directories(rvx_run_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/apps)
target_compile_definitions(rvx_run_support PRIVATE RVX_RVX_EXE="$<TARGET_FILE:rvx>")

# DICOM files written at test time (series with chosen geometry, values and defects; RT plans and
# structure sets).
add_library(rvx_dicom_test_writer STATIC io/dicom_test_writer.h io/dicom_test_writer.cpp
            io/rt_test_writer.h io/rt_test_writer.cpp)
target_link_libraries(rvx_dicom_test_writer PUBLIC glm::glm DCMTK::dcmdata DCMTK::dcmjpeg DCMTK::dcmjpls)
target_include_directories(rvx_dicom_test_writer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/io)

# libs/scene
rvx_test(scene_tests SANITIZE SOURCES scene/volume_test.cpp scene/mesh_test.cpp scene/camera_test.cpp
         scene/classification_test.cpp scene/classification_presets_test.cpp scene/label_volume_test.cpp
         scene/histogram_test.cpp scene/scene_description_test.cpp scene/beam_test.cpp scene/structure_set_test.cpp
         scene/huge_pages_test.cpp
         LIBS rvx_scene)

# libs/render: the caster and tiles, the volume half, the surface half.
rvx_test(render_tests SANITIZE SOURCES render/caster_test.cpp render/refine_test.cpp render/tiles_test.cpp
         render/volume/compositor_test.cpp render/volume/volume_sampler_test.cpp render/volume/accuracy_test.cpp
         render/volume/empty_space_test.cpp render/volume/label_render_test.cpp render/volume/shading_test.cpp
         render/volume/non_finite_test.cpp render/volume/preintegration_test.cpp
         render/volume/beam_highlight_test.cpp
         LIBS rvx_render TBB::tbb)
# Frames on several std::threads at once: the caster alone (no test support, so no io/), which
# is all the ThreadSanitizer tree of docs/robustness.md has to build.
add_executable(concurrency_tests render/concurrency_test.cpp)
target_link_libraries(concurrency_tests PRIVATE rvx_render GTest::gtest GTest::gtest_main)
gtest_discover_tests(concurrency_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS sanitize)
set_property(GLOBAL APPEND PROPERTY RVX_SANITIZE_TESTS concurrency_tests)
rvx_test(surface_tests SOURCES render/surface/surface_methods_test.cpp render/surface/intersect_test.cpp
         render/surface/bounding_rects_test.cpp
         LIBS rvx_render rvx_bench TBB::tbb)

# libs/cli
rvx_test(cli_unit_tests SOURCES cli/rt_spec_test.cpp cli/scene_job_test.cpp LIBS rvx_cli)

# io/
rvx_test(io_tests SANITIZE SOURCES io/png_test.cpp io/label_table_io_test.cpp io/atomic_file_test.cpp io/scene_file_test.cpp
         io/secondary_capture_test.cpp
         LIBS rvx_io rvx_render nlohmann_json::nlohmann_json DCMTK::dcmdata)
rvx_test(dicom_tests SANITIZE SOURCES io/dicom_series_test.cpp io/nifti_roundtrip_test.cpp io/dicom_reader_test.cpp
         LIBS rvx_io rvx_dicom_test_writer)
rvx_test(io_robustness_tests SANITIZE SOURCES io/volume_robustness_test.cpp io/mesh_placement_test.cpp io/mesh_reader_test.cpp
         io/volume_reader_test.cpp io/volume_exact_type_test.cpp
         LIBS rvx_io ZLIB::ZLIB)
# The robustness corpus (robustness_corpus.h) through the readers and the caster in one process:
# the sanitizer stage's corpus run (the run through rvx is robustness_corpus_tests).
rvx_test(reader_corpus_tests SANITIZE SOURCES io/reader_corpus_test.cpp LIBS rvx_io rvx_render)
target_compile_definitions(reader_corpus_tests PRIVATE RVX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Radiotherapy files: RT Plan, RT Structure Set, and the scenes they make.
rvx_test(rt_tests SANITIZE SOURCES io/rt_plan_test.cpp io/rt_struct_test.cpp io/rt_scene_test.cpp
         LIBS rvx_io rvx_dicom_test_writer nlohmann_json::nlohmann_json)
# Peak RSS of loading a 512x512x600 CT series; generates ~300 MB in the temp folder first.
add_executable(dicom_load_memory io/dicom_load_memory.cpp)
target_link_libraries(dicom_load_memory PRIVATE rvx_io rvx_cli rvx_dicom_test_writer)
add_test(NAME dicom_load_memory COMMAND dicom_load_memory)
set_tests_properties(dicom_load_memory PROPERTIES LABELS slow TIMEOUT 900)

# apps/rvx/bench: the studies' own parts (head-mesh extraction, chart).
rvx_test(bench_tests SOURCES bench/head_mesh_test.cpp bench/chart_svg_test.cpp bench/vtk_peer_test.cpp bench/stability_test.cpp
         LIBS rvx_bench)

# The rvx executable as a user runs it: options, bad input, DICOM, classification, bench.
rvx_test(cli_tests SOURCES apps/rvx_cli_test.cpp LIBS rvx_run_support nlohmann_json::nlohmann_json)
rvx_test(dicom_cli_tests SOURCES apps/rvx_dicom_cli_test.cpp
         LIBS rvx_run_support rvx_dicom_test_writer nlohmann_json::nlohmann_json)
rvx_test(classify_cli_tests SOURCES apps/rvx_classify_cli_test.cpp LIBS rvx_run_support)
rvx_test(bench_cli_tests SOURCES apps/rvx_bench_cli_test.cpp LIBS rvx_run_support)
rvx_test(scene_cli_tests SOURCES apps/rvx_scene_cli_test.cpp LIBS rvx_run_support)
add_dependencies(scene_cli_tests rvx)
rvx_test(rt_cli_tests SOURCES apps/rvx_rt_cli_test.cpp LIBS rvx_run_support rvx_dicom_test_writer nlohmann_json::nlohmann_json)
add_dependencies(cli_tests rvx)
add_dependencies(dicom_cli_tests rvx)
add_dependencies(classify_cli_tests rvx)
add_dependencies(bench_cli_tests rvx)
add_dependencies(rt_cli_tests rvx)

if(RVX_BUILD_GUI)
  # The executable from outside (screenshots, scene files, Xvfb baseline) ...
  rvx_test(gui_tests SOURCES gui/rendervox_test.cpp LIBS rvx_io rvx_render)
  target_compile_definitions(gui_tests PRIVATE RVX_RENDERVOX_EXE="$<TARGET_FILE:rendervox>")
  add_dependencies(gui_tests rendervox rvx)
  # ... and the window from inside, with QTest events on the offscreen platform (own main()).
  find_package(Qt6 REQUIRED COMPONENTS Test)
  add_executable(gui_window_tests gui/main_window_test.cpp)
  target_link_libraries(gui_window_tests PRIVATE rvx_gui rvx_dicom_test_writer rvx_test_support Qt6::Test GTest::gtest)
  target_compile_definitions(gui_window_tests PRIVATE RVX_RVX_EXE="$<TARGET_FILE:rvx>")
  add_dependencies(gui_window_tests rvx)
  gtest_discover_tests(gui_window_tests DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 300 ENVIRONMENT "QT_QPA_PLATFORM=offscreen")
  # The interaction bench runs end to end on the paper scene (a short drag); it reports timings
  # and asserts none (docs/interaction.md). Slow: it loads Colin27 and makes the head mesh.
  add_test(NAME InteractionBench.Runs COMMAND rendervox_interaction_bench --drags 1 --moves 10)
  set_tests_properties(InteractionBench.Runs PROPERTIES LABELS slow TIMEOUT 300 ENVIRONMENT "QT_QPA_PLATFORM=offscreen")
endif()

# Robustness corpus (issue 14): truncated, bit-flipped and hand-made files through rvx.
rvx_test(robustness_corpus_tests SOURCES apps/rvx_robustness_corpus_test.cpp LIBS rvx_io)
target_compile_definitions(robustness_corpus_tests PRIVATE RVX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(robustness_corpus_tests rvx)

# The include rules of docs/architecture.md, on the source tree.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME Architecture.IncludeRules
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_includes.py ${PROJECT_SOURCE_DIR})
rvx_test(robustness_cli_tests SOURCES apps/rvx_robustness_cli_test.cpp
         LIBS rvx_dicom_test_writer nlohmann_json::nlohmann_json)
add_dependencies(robustness_cli_tests rvx)

# The package's desktop integration (MIME types, desktop file, icon) and the installed
# executables' libraries (no Embree).
set(rvx_installed_executables $<TARGET_FILE:rvx>)
if(RVX_BUILD_GUI)
  list(APPEND rvx_installed_executables $<TARGET_FILE:rendervox>)
endif()
add_test(NAME Packaging.DesktopIntegration
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/packaging/check_desktop_integration.py
                 ${PROJECT_SOURCE_DIR} ${rvx_installed_executables})

# The sanitizer stage's executables, the fuzz corpora's replays (fuzz/) included.
get_property(rvx_sanitize_tests GLOBAL PROPERTY RVX_SANITIZE_TESTS)
add_custom_target(sanitize_tests DEPENDS ${rvx_sanitize_tests} ${RVX_FUZZ_REPLAYS})
