find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per room; tests are discovered so ctest lists each case.
function(rvx_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    RVX_TESTDATA_DIR="${PROJECT_SOURCE_DIR}/testdata"
    RVX_RVX_EXE="$<TARGET_FILE:rvx>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

rvx_test(scene_tests SOURCES scene/volume_test.cpp scene/camera_test.cpp scene/classification_test.cpp
         LIBS rvx_scene)
rvx_test(render_tests SOURCES render/compositor_test.cpp render/caster_test.cpp
         LIBS rvx_render)
rvx_test(io_tests SOURCES io/volume_io_test.cpp io/mesh_io_test.cpp io/png_test.cpp
         LIBS rvx_io rvx_render)
rvx_test(cli_tests SOURCES apps/rvx_cli_test.cpp LIBS rvx_io rvx_render)
add_dependencies(cli_tests rvx)

# Classification, segmentation, sampling accuracy, empty-space skipping, speed-accuracy chart.
rvx_test(classify_scene_tests SOURCES scene/classification_presets_test.cpp scene/label_volume_test.cpp
         LIBS rvx_scene)
rvx_test(classify_render_tests SOURCES render/accuracy_test.cpp render/empty_space_test.cpp
         render/label_render_test.cpp render/shading_test.cpp render/chart_svg_test.cpp
         LIBS rvx_render)
rvx_test(classify_io_tests SOURCES io/label_table_io_test.cpp LIBS rvx_io rvx_render)
rvx_test(classify_cli_tests SOURCES apps/rvx_classify_cli_test.cpp LIBS rvx_io rvx_render)
add_dependencies(classify_cli_tests rvx)
