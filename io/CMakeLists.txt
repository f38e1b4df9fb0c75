# Readers and writers. The only place that knows file formats and the libraries behind them.
find_package(ITK REQUIRED COMPONENTS ITKCommon ITKIOImageBase ITKIONIFTI ITKIOMeta ITKIOGDCM ITKMesh)
include(${ITK_USE_FILE})
find_package(OpenMesh REQUIRED)
find_package(PNG REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(DCMTK REQUIRED CONFIG)
find_package(ZLIB REQUIRED)
find_package(GDCM REQUIRED CONFIG)

add_library(rvx_io
  volume_io.h volume_io.cpp
  nifti_header.h nifti_header.cpp
  metaimage_header.h metaimage_header.cpp
  mesh_io.h mesh_io.cpp
  mesh_parsers.h mesh_parsers.cpp
  polygon_triangulation.h polygon_triangulation.cpp
  input_file.h input_file.cpp
  png.h png.cpp
  transfer_function_io.h transfer_function_io.cpp
  label_table_io.h label_table_io.cpp
  label_volume_io.h label_volume_io.cpp
  scene_loader.h scene_loader.cpp
  scene_file.h scene_file.cpp
  secondary_capture.h secondary_capture.cpp
  atomic_file.h atomic_file.cpp
  file_types.h file_types.cpp
  json_document.h
  load_control.h
  dicom_series.h dicom_series.cpp
  siemens_csa.h siemens_csa.cpp
  jpeg2000_frames.h jpeg2000_frames.cpp
  dicom_attributes.h dicom_attributes.cpp
  name_selection.h name_selection.cpp
  rt_plan.h rt_plan.cpp
  rt_struct.h rt_struct.cpp
  rt_scene.h rt_scene.cpp
  mask_surface.h mask_surface.cpp
)
target_include_directories(rvx_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(rvx_io PUBLIC rvx_scene PRIVATE ${ITK_LIBRARIES} OpenMeshCore OpenMeshTools PNG::PNG nlohmann_json::nlohmann_json
  DCMTK::dcmdata DCMTK::dcmrt DCMTK::dcmjpeg DCMTK::dcmjpls ZLIB::ZLIB gdcmMSFF)
target_compile_definitions(rvx_io PRIVATE _USE_MATH_DEFINES)

# Debian's ITK 5.2 headers recognise only GCC (itk_compiler_detection.h stops with "Unsupported
# compiler" under clang); the fuzzing tree (clang) builds the files that include ITK as if
# compiled by a GCC-compatible compiler, which clang is.
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  set_source_files_properties(volume_io.cpp mask_surface.cpp PROPERTIES COMPILE_OPTIONS
    "-U__clang__;-U__GNUC__;-D__GNUC__=5;-U__GNUC_MINOR__;-D__GNUC_MINOR__=0;-DGLM_COMPILER=0")
endif()
