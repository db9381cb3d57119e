faceover_test(plugin_params_test SOURCES params_test.cpp LIBS faceover_plugin_core)
# Drives the real faceover.so through the C ABI, as a host would.
faceover_test(plugin_entry_test SOURCES entry_test.cpp LIBS faceover::abi ${CMAKE_DL_LIBS})
add_dependencies(plugin_entry_test faceover_plugin)
target_compile_definitions(plugin_entry_test PRIVATE FACEOVER_PLUGIN_PATH="$<TARGET_FILE:faceover_plugin>")
# End to end: the real vshost runs the real faceover.so on real footage.
faceover_test(plugin_end_to_end_test SOURCES end_to_end_test.cpp LIBS faceover::support nlohmann_json::nlohmann_json)
add_dependencies(plugin_end_to_end_test faceover_plugin vshost)
target_compile_definitions(plugin_end_to_end_test PRIVATE
  FACEOVER_PLUGIN_PATH="$<TARGET_FILE:faceover_plugin>" VSHOST_PATH="$<TARGET_FILE:vshost>")
