find_package(ZLIB REQUIRED)
# Studies and benchmarks behind `rvx bench` and `rvx chart`: bench scenes (the seed paper's Colin27
# scene and its head surface: ITK segmentation, OpenMesh decimation, a cache), the measurements
# (paper tables, surface pass, Embree peer, speed-accuracy study), their reports (tables, JSON,
# SVG), and Google Benchmark programs. The renderer and io/ never include anything from here.
find_package(embree 3 QUIET)
find_package(nlohmann_json REQUIRED)
find_package(ITK REQUIRED COMPONENTS ITKCommon ITKIOImageBase ITKIONIFTI ITKThresholding
  ITKConnectedComponents ITKLabelMap ITKMesh ITKImageGrid ITKBinaryMathematicalMorphology)
include(${ITK_USE_FILE})
find_package(OpenMesh REQUIRED)

add_library(rvx_bench
  machine_load.h machine_load.cpp
  paper_bench.h paper_bench.cpp
  paper_scene.h paper_scene.cpp
  paper_measurements.h paper_measurements.cpp
  paper_report.h paper_report.cpp
  method_run.h method_run.cpp
  table_text.h table_text.cpp
  head_mesh.h head_mesh.cpp
  embree_all_hits.h embree_all_hits.cpp
  surface_pass.h surface_pass.cpp
  closed_mesh_rays.h closed_mesh_rays.cpp
  speed_accuracy.h speed_accuracy.cpp
  chart_svg.h chart_svg.cpp
  stability.h stability.cpp
  ct_phantom.h ct_phantom.cpp
  vtk_peer.h vtk_peer.cpp
  image_compare.h image_compare.cpp
  peers_bench.h peers_bench.cpp
  beams_bench.h beams_bench.cpp
)
# UBSan, sanitizer builds only (docs/robustness.md): ITK 5.2's ConnectedComponentImageFilter
# (ScanlineFilterCommon::SetupLineOffsets) builds a neighbourhood iterator over a buffer-less
# "pretend" image only to read its offsets, and ConstNeighborhoodIterator::SetPixelPointers
# (itkConstNeighborhoodIterator.hxx:705) adds them to the null buffer pointer: "applying non-zero
# offset to null pointer". Those pointers are never dereferenced. Only that check, only this file
# (runtime suppressions do not apply with -fno-sanitize-recover).
if(RVX_SANITIZE MATCHES "undefined")
  set_source_files_properties(head_mesh.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=pointer-overflow)
endif()
target_include_directories(rvx_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(rvx_bench PUBLIC rvx_render rvx_io PRIVATE TBB::tbb ${ITK_LIBRARIES} OpenMeshCore OpenMeshTools
  nlohmann_json::nlohmann_json ZLIB::ZLIB ${CMAKE_DL_LIBS})
# The VTK peer's script runs from the source tree in a build, from share/rendervox when installed.
target_compile_definitions(rvx_bench PRIVATE RVX_VTK_PEER_SCRIPT_SOURCE="${CMAKE_CURRENT_SOURCE_DIR}/vtk_peer.py")
install(FILES vtk_peer.py DESTINATION share/rendervox)
# The Embree peer is a module loaded at run time (embree_peer.h), beside the executables and not
# installed: the installed rvx and rendervox do not depend on Embree.
if(embree_FOUND)
  add_library(rvx_embree_peer MODULE embree_peer.h embree_peer.cpp)
  target_include_directories(rvx_embree_peer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/.. ${PROJECT_SOURCE_DIR}/libs)
  target_link_libraries(rvx_embree_peer PRIVATE embree TBB::tbb glm::glm)
  set_target_properties(rvx_embree_peer PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin
    CXX_VISIBILITY_PRESET hidden)
  add_dependencies(rvx_bench rvx_embree_peer)
  message(STATUS "rvx bench: Embree ${embree_VERSION} found, timed beside our methods (module, not installed)")
else()
  message(STATUS "rvx bench: Embree 3 not found, bench runs without it")
endif()

if(RVX_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_executable(surface_methods_gbench surface_methods_gbench.cpp)
    target_link_libraries(surface_methods_gbench PRIVATE rvx_bench benchmark::benchmark)
    add_executable(paper_frame_gbench paper_frame_gbench.cpp)
    target_link_libraries(paper_frame_gbench PRIVATE rvx_bench benchmark::benchmark)
  endif()
endif()
