# Scene model and hybrid caster: plain C++20 with GLM and TBB only (no Qt, ITK, DCMTK, OpenMesh).
add_library(rvx_scene
  scene/result.h
  scene/volume.h scene/volume.cpp
  scene/volume_bricks.h scene/volume_bricks.cpp
  scene/huge_pages.h scene/huge_pages.cpp
  scene/mesh.h scene/mesh.cpp
  scene/beam.h scene/beam.cpp
  scene/structure_set.h scene/structure_set.cpp
  scene/camera.h scene/camera.cpp
  scene/classification.h scene/classification.cpp
  scene/label_volume.h scene/label_volume.cpp
  scene/scene.h scene/scene.cpp
  scene/scene_request.h
  scene/scene_description.h scene/scene_description.cpp
  scene/histogram.h scene/histogram.cpp
  scene/orientation.h scene/orientation.cpp
  scene/patient_study.h
  scene/demo_scene.h scene/demo_scene.cpp
)
target_include_directories(rvx_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rvx_scene PUBLIC glm::glm)
target_compile_definitions(rvx_scene PUBLIC GLM_ENABLE_EXPERIMENTAL)

add_library(rvx_render
  render/caster.h render/caster.cpp
  render/image.h render/image.cpp
  render/stats.h render/stats.cpp
  render/tiles.h render/tiles.cpp
  render/pixel_rect.h
  render/refine.h render/refine.cpp
  render/timing.h
  render/frame_cache.h render/frame_cache_parts.h render/frame_cache.cpp
  render/surface/methods.h render/surface/methods.cpp
  render/surface/intersect.h render/surface/intersect.cpp
  render/surface/prepared_faces.h render/surface/prepared_faces.cpp
  render/surface/hits.h
  render/surface/ray_tester.h
  render/surface/brute.h render/surface/brute.cpp
  render/surface/bounding_rects.h render/surface/bounding_rects.cpp
  render/surface/viewport_grid.h render/surface/viewport_grid.cpp
  render/surface/dispatch.h render/surface/dispatch.cpp
  render/volume/volume_sampler.h
  render/volume/classification_lut.h render/volume/classification_lut.cpp
  render/volume/label_classifier.h render/volume/label_classifier.cpp
  render/volume/empty_space.h render/volume/empty_space.cpp
  render/volume/occupied_depth.h render/volume/occupied_depth.cpp
  render/volume/shading.h
  render/volume/preintegration.h render/volume/preintegration.cpp
  render/volume/accumulator.h
  render/volume/four_samples.h
  render/volume/compositor.h
  render/volume/dispatch.h
)
target_include_directories(rvx_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rvx_render PUBLIC rvx_scene PRIVATE TBB::tbb Threads::Threads)

# The command line's vocabulary, shared by rvx and rendervox: the render options declared once,
# strict value parsers, and the mapping of scene and settings fields to flags for messages.
add_library(rvx_cli
  cli/options.h cli/options.cpp
  cli/parse.h cli/parse.cpp
  cli/rt_spec.h cli/rt_spec.cpp
  cli/render_job.h
  cli/scene_job.h cli/scene_job.cpp
)
target_include_directories(rvx_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rvx_cli PUBLIC rvx_render rvx_scene)
