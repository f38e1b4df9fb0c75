# Scene model and hybrid caster: plain C++20 with GLM and TBB only (no Qt, ITK, DCMTK, OpenMesh).
add_library(rvx_scene
  scene/result.h
  scene/volume.h scene/volume.cpp
  scene/mesh.h scene/mesh.cpp
  scene/beam.h scene/beam.cpp
  scene/structure_set.h scene/structure_set.cpp
  scene/camera.h scene/camera.cpp
  scene/classification.h scene/classification.cpp
  scene/label_volume.h scene/label_volume.cpp
  scene/scene.h scene/scene.cpp
  scene/scene_request.h
  scene/demo_scene.h scene/demo_scene.cpp
)
target_include_directories(rvx_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rvx_scene PUBLIC glm::glm)
target_compile_definitions(rvx_scene PUBLIC GLM_ENABLE_EXPERIMENTAL)

add_library(rvx_render
  render/image.h render/image.cpp
  render/stats.h render/stats.cpp
  render/intersect.h render/intersect.cpp
  render/surface_methods.h render/surface_methods.cpp
  render/brute.h render/brute.cpp
  render/bounding_rects.h render/bounding_rects.cpp
  render/viewport_grid.h render/viewport_grid.cpp
  render/rays.h render/rays.cpp
  render/volume_sampler.h
  render/label_classifier.h render/label_classifier.cpp
  render/empty_space.h render/empty_space.cpp
  render/chart_svg.h render/chart_svg.cpp
  render/speed_accuracy.h render/speed_accuracy.cpp
  render/compositor.h
  render/caster.h render/caster.cpp
  render/options.h render/options.cpp
  render/closed_mesh_rays.h render/closed_mesh_rays.cpp
  render/surface_pass.h render/surface_pass.cpp
)
target_include_directories(rvx_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rvx_render PUBLIC rvx_scene TBB::tbb Threads::Threads)
