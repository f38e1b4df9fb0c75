add_executable(rendervox main.cpp)
target_link_libraries(rendervox PRIVATE rvx_gui)
install(TARGETS rendervox RUNTIME DESTINATION bin)
