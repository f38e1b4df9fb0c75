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

rvx_test(scene_tests SOURCES scene/volume_test.cpp scene/camera_test.cpp scene/classification_test.cpp
         LIBS rvx_scene)
rvx_test(render_tests SOURCES render/compositor_test.cpp render/caster_test.cpp
         LIBS rvx_render)
rvx_test(surface_tests SOURCES render/surface_methods_test.cpp render/intersect_test.cpp render/rays_test.cpp
         LIBS rvx_render)
rvx_test(io_tests SOURCES io/volume_io_test.cpp io/mesh_io_test.cpp io/png_test.cpp
         LIBS rvx_io rvx_render)
rvx_test(cli_tests SOURCES apps/rvx_cli_test.cpp LIBS rvx_io rvx_render)
add_dependencies(cli_tests rvx)

if(RVX_BUILD_GUI)
  rvx_test(gui_tests SOURCES gui/rendervox_test.cpp LIBS rvx_io)
  target_compile_definitions(gui_tests PRIVATE RVX_RENDERVOX_EXE="$<TARGET_FILE:rendervox>")
  add_dependencies(gui_tests rendervox)
endif()
