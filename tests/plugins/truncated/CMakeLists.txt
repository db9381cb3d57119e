# Test plugin 'truncated' for the host tests (see tests/plugins/truncated/truncated.c). A MODULE with
# hidden visibility: only what VSP_EXPORT marks leaves the shared object.
add_library(vsp_test_truncated MODULE truncated.c)
target_link_libraries(vsp_test_truncated PRIVATE faceover::abi faceover_build_flags)
set_target_properties(vsp_test_truncated PROPERTIES PREFIX "" C_VISIBILITY_PRESET hidden)
target_link_options(vsp_test_truncated PRIVATE -Wl,-z,defs)
