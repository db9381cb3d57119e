# Test plugin 'failing' for the host tests (see tests/plugins/failing/failing.c). A MODULE with
# hidden visibility: only what VSP_EXPORT marks leaves the shared object.
add_library(vsp_test_failing MODULE failing.c)
target_link_libraries(vsp_test_failing PRIVATE faceover::abi faceover_build_flags)
set_target_properties(vsp_test_failing PROPERTIES PREFIX "" C_VISIBILITY_PRESET hidden)
target_link_options(vsp_test_failing PRIVATE -Wl,-z,defs)
