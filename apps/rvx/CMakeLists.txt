add_subdirectory(bench)
add_executable(rvx main.cpp commands.h cmd_render.cpp cmd_chart.cpp cmd_bench.cpp cmd_bench_stability.cpp cmd_bench_peers.cpp
  cmd_bench_beams.cpp bench_flags.h bench_flags.cpp cmd_series.cpp cmd_info.cpp cmd_convert.cpp cmd_plan.cpp progress.h
  progress.cpp volume_json.h)
find_package(nlohmann_json REQUIRED)
target_link_libraries(rvx PRIVATE rvx_cli rvx_render rvx_io rvx_bench nlohmann_json::nlohmann_json TBB::tbb)
install(TARGETS rvx RUNTIME DESTINATION bin)
