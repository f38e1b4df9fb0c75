add_executable(rvx main.cpp commands.h cmd_render.cpp cmd_bench.cpp)
target_link_libraries(rvx PRIVATE rvx_render rvx_io rvx_bench)
install(TARGETS rvx RUNTIME DESTINATION bin)
