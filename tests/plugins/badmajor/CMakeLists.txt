# Test plugin 'badmajor' for the host tests (see tests/plugins/badmajor/badmajor.c). A MODULE with
# hidden visibility: only what VSP_EXPORT marks leaves the shared object.
add_library(vsp_test_badmajor MODULE badmajor.c)
target_link_libraries(vsp_test_badmajor PRIVATE faceover::abi faceover_build_flags)
set_target_properties(vsp_test_badmajor PROPERTIES PREFIX "" C_VISIBILITY_PRESET hidden)
target_link_options(vsp_test_badmajor PRIVATE -Wl,-z,defs)
