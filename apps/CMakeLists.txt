add_subdirectory(rvx)
if(RVX_BUILD_GUI)
  add_subdirectory(rendervox)
endif()
