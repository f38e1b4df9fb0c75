# Qt6 Widgets front end. Qt's `emit` keyword clashes with TBB headers: QT_NO_KEYWORDS, and no
# TBB header is included here (the caster's public header has none).
find_package(Qt6 REQUIRED COMPONENTS Widgets)
add_library(rvx_gui main_window.h main_window.cpp)
set_target_properties(rvx_gui PROPERTIES AUTOMOC ON)
target_compile_definitions(rvx_gui PUBLIC QT_NO_KEYWORDS)
target_include_directories(rvx_gui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(rvx_gui PUBLIC Qt6::Widgets rvx_cli rvx_render rvx_io)
