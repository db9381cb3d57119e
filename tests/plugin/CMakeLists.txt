faceover_test(plugin_params_test SOURCES params_test.cpp LIBS faceover_plugin_core)
# Drives the real faceover.so through the C ABI, as a host would.
faceover_test(plugin_entry_test SOURCES entry_test.cpp LIBS faceover::abi ${CMAKE_DL_LIBS})
add_dependencies(plugin_entry_test faceover_plugin)
target_compile_definitions(plugin_entry_test PRIVATE FACEOVER_PLUGIN_PATH="$<TARGET_FILE:faceover_plugin>")
