# Qt6 Widgets front end. Qt's `emit` keyword clashes with TBB headers: QT_NO_KEYWORDS, and no
# TBB header is included here (the renderer's public headers have none).
find_package(Qt6 REQUIRED COMPONENTS Widgets)
add_library(rvx_gui
  application.h application.cpp
  main_window.h main_window.cpp
  scene_model.h scene_model.cpp
  volume_info.h volume_info.cpp
  render_controller.h render_controller.cpp
  render_view.h render_view.cpp
  overlay.h overlay.cpp
  colours.h colours.cpp
  transfer_function_editor.h transfer_function_editor.cpp
  classification_panel.h classification_panel.cpp
  segmentation_panel.h segmentation_panel.cpp
  objects_panel.h objects_panel.cpp
  beams_panel.h beams_panel.cpp
  render_settings_panel.h render_settings_panel.cpp
  dicom_browser.h dicom_browser.cpp
  background_task.h background_task.cpp
  image_export.h image_export.cpp
  export_dialog.h export_dialog.cpp
  recent_files.h recent_files.cpp
)
set_target_properties(rvx_gui PROPERTIES AUTOMOC ON)
target_compile_definitions(rvx_gui PUBLIC QT_NO_KEYWORDS)
target_include_directories(rvx_gui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(rvx_gui PUBLIC Qt6::Widgets rvx_cli rvx_render rvx_io Threads::Threads)
