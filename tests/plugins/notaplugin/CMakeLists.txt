# Test plugin 'notaplugin' for the host tests (see tests/plugins/notaplugin/notaplugin.c). A MODULE with
# hidden visibility: only what VSP_EXPORT marks leaves the shared object.
add_library(vsp_test_notaplugin MODULE notaplugin.c)
target_link_libraries(vsp_test_notaplugin PRIVATE faceover::abi faceover_build_flags)
set_target_properties(vsp_test_notaplugin PROPERTIES PREFIX "" C_VISIBILITY_PRESET hidden)
target_link_options(vsp_test_notaplugin PRIVATE -Wl,-z,defs)
