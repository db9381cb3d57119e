# The faceover plugin: a MODULE library that exports exactly one symbol,
# vsp_plugin_get_api (see host_sdk_stub/abi/include/vsp/vsp_plugin.h).
add_library(faceover_plugin MODULE src/entry.cpp src/instance.cpp src/params.cpp src/pipeline.cpp)
set_target_properties(faceover_plugin PROPERTIES
  OUTPUT_NAME faceover PREFIX ""
  C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(faceover_plugin PRIVATE faceover_build_flags faceover::abi faceover::support
  faceover::colour Threads::Threads)
# Only the entry symbol leaves the module, even from the static libraries linked in.
target_link_options(faceover_plugin PRIVATE
  -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/src/exports.map -Wl,--no-undefined)
