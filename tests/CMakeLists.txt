# tests/ mirrors the source tree: tests/<module>/<sub-module>/<file>_test.cpp tests
# <module>/<sub-module>/src/<file>.cpp. Integration tests live in tests/integration.
file(GLOB_RECURSE _faceover_test_lists RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS */CMakeLists.txt)
list(SORT _faceover_test_lists)
foreach(list_file ${_faceover_test_lists})
  get_filename_component(dir ${list_file} DIRECTORY)
  add_subdirectory(${dir})
endforeach()
