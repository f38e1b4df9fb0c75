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
rvx_test(surface_tests SOURCES render/surface_methods_test.cpp render/intersect_test.cpp render/rays_test.cpp
         LIBS rvx_render)
rvx_test(head_mesh_tests SOURCES io/head_mesh_test.cpp LIBS rvx_io)
rvx_test(io_tests SOURCES io/volume_io_test.cpp io/mesh_io_test.cpp io/png_test.cpp
         LIBS rvx_io rvx_render)
rvx_test(cli_tests SOURCES apps/rvx_cli_test.cpp LIBS rvx_io rvx_render)
add_dependencies(cli_tests rvx)
rvx_test(bench_cli_tests SOURCES apps/rvx_bench_cli_test.cpp LIBS rvx_render)
add_dependencies(bench_cli_tests rvx)
