# One Google Benchmark program per area; see docs/performance.md for the numbers.
file(GLOB _faceover_bench_lists RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS */CMakeLists.txt)
foreach(list_file ${_faceover_bench_lists})
  get_filename_component(dir ${list_file} DIRECTORY)
  add_subdirectory(${dir})
endforeach()
