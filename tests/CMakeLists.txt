add_subdirectory(fuzz)
if(RVX_FUZZ)
  return()  # a fuzzing tree builds the harnesses only
endif()

find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per room; tests are discovered so ctest lists each case.
function(rvx_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} rvx_test_support GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE RVX_RVX_EXE="$<TARGET_FILE:rvx>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

# Golden-image comparison and other helpers shared by the test executables.
add_library(rvx_test_support STATIC test_support.h test_support.cpp)
target_link_libraries(rvx_test_support PUBLIC rvx_io rvx_render GTest::gtest)
target_include_directories(rvx_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(rvx_test_support PUBLIC RVX_TESTDATA_DIR="${PROJECT_SOURCE_DIR}/testdata")

rvx_test(scene_tests SOURCES scene/volume_test.cpp scene/mesh_test.cpp scene/camera_test.cpp scene/classification_test.cpp
         LIBS rvx_scene)
rvx_test(render_tests SOURCES render/compositor_test.cpp render/caster_test.cpp render/volume_sampler_test.cpp
         LIBS rvx_render)
rvx_test(surface_tests SOURCES render/surface_methods_test.cpp render/intersect_test.cpp render/rays_test.cpp
         render/bounding_rects_test.cpp
         LIBS rvx_render)
rvx_test(head_mesh_tests SOURCES io/head_mesh_test.cpp LIBS rvx_io)
rvx_test(io_tests SOURCES io/png_test.cpp
         LIBS rvx_io rvx_render)
rvx_test(cli_tests SOURCES apps/rvx_cli_test.cpp LIBS rvx_io rvx_render)
add_dependencies(cli_tests rvx)

if(RVX_BUILD_GUI)
  rvx_test(gui_tests SOURCES gui/rendervox_test.cpp LIBS rvx_io)
  target_compile_definitions(gui_tests PRIVATE RVX_RENDERVOX_EXE="$<TARGET_FILE:rendervox>")
  add_dependencies(gui_tests rendervox)
endif()

# Patient data I/O (issue 5): DICOM series assembly on generated and real files, NIfTI and
# mesh robustness, and the rvx series/info/convert commands.
find_package(DCMTK REQUIRED CONFIG)
find_package(ZLIB REQUIRED)
find_package(nlohmann_json REQUIRED)
add_library(rvx_dicom_test_writer STATIC io/dicom_test_writer.h io/dicom_test_writer.cpp)
target_link_libraries(rvx_dicom_test_writer PUBLIC glm::glm DCMTK::dcmdata DCMTK::dcmjpeg DCMTK::dcmjpls)
rvx_test(dicom_tests SOURCES io/dicom_series_test.cpp io/nifti_roundtrip_test.cpp io/dicom_reader_test.cpp
         LIBS rvx_io rvx_dicom_test_writer)
target_include_directories(dicom_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/io)
rvx_test(io_robustness_tests SOURCES io/volume_robustness_test.cpp io/mesh_placement_test.cpp io/mesh_reader_test.cpp io/volume_reader_test.cpp
         LIBS rvx_io ZLIB::ZLIB)
rvx_test(dicom_cli_tests SOURCES apps/rvx_dicom_cli_test.cpp
         LIBS rvx_io rvx_dicom_test_writer nlohmann_json::nlohmann_json)
target_include_directories(dicom_cli_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/io)
add_dependencies(dicom_cli_tests rvx)
# Peak RSS of loading a 512x512x600 CT series; generates ~300 MB in the temp folder first.
add_executable(dicom_load_memory io/dicom_load_memory.cpp)
target_link_libraries(dicom_load_memory PRIVATE rvx_io rvx_dicom_test_writer)
target_include_directories(dicom_load_memory PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/io)
add_test(NAME dicom_load_memory COMMAND dicom_load_memory)
set_tests_properties(dicom_load_memory PROPERTIES LABELS slow TIMEOUT 900)

# Classification, segmentation, sampling accuracy, empty-space skipping, speed-accuracy chart.
rvx_test(classify_scene_tests SOURCES scene/classification_presets_test.cpp scene/label_volume_test.cpp
         LIBS rvx_scene)
rvx_test(classify_render_tests SOURCES render/accuracy_test.cpp render/empty_space_test.cpp
         render/label_render_test.cpp render/shading_test.cpp render/chart_svg_test.cpp
         LIBS rvx_render)
rvx_test(classify_io_tests SOURCES io/label_table_io_test.cpp LIBS rvx_io rvx_render)
rvx_test(classify_cli_tests SOURCES apps/rvx_classify_cli_test.cpp LIBS rvx_io rvx_render)
add_dependencies(classify_cli_tests rvx)

rvx_test(bench_cli_tests SOURCES apps/rvx_bench_cli_test.cpp LIBS rvx_render)
add_dependencies(bench_cli_tests rvx)

# Robustness corpus (issue 14): truncated, bit-flipped and hand-made files through rvx.
rvx_test(robustness_corpus_tests SOURCES apps/rvx_robustness_corpus_test.cpp LIBS rvx_io)
target_compile_definitions(robustness_corpus_tests PRIVATE RVX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(robustness_corpus_tests rvx)
