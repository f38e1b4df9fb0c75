add_executable(rendervox main.cpp)
target_link_libraries(rendervox PRIVATE rvx_gui)
install(TARGETS rendervox RUNTIME DESTINATION bin)

# The interaction measurement on the paper scene (mouse move -> first frame, refinement, UI
# stalls); a bench, not installed.
add_executable(rendervox_interaction_bench interaction_bench.cpp)
target_link_libraries(rendervox_interaction_bench PRIVATE rvx_gui rvx_bench)
