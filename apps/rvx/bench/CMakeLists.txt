# Benchmarks behind `rvx bench`: library code (reads real data through io/, optionally times Embree) and
# Google Benchmark programs. Nothing here runs under ctest.
find_package(embree 3 QUIET)
find_package(nlohmann_json REQUIRED)

add_library(rvx_bench
  paper_bench.h paper_bench.cpp
  embree_all_hits.h embree_all_hits.cpp
)
target_include_directories(rvx_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(rvx_bench PUBLIC rvx_render rvx_io PRIVATE nlohmann_json::nlohmann_json)
if(embree_FOUND)
  target_link_libraries(rvx_bench PRIVATE embree)
  target_compile_definitions(rvx_bench PRIVATE RVX_HAVE_EMBREE=1)
  message(STATUS "rvx bench: Embree ${embree_VERSION} found, timed beside our methods")
else()
  message(STATUS "rvx bench: Embree 3 not found, bench runs without it")
endif()

if(RVX_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_executable(surface_methods_gbench surface_methods_gbench.cpp)
    target_link_libraries(surface_methods_gbench PRIVATE rvx_render benchmark::benchmark)
    add_executable(paper_frame_gbench paper_frame_gbench.cpp)
    target_link_libraries(paper_frame_gbench PRIVATE rvx_bench benchmark::benchmark)
  endif()
endif()
