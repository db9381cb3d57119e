# Test plugin 'throwing' (C++): its process() throws inside and catches at the
# boundary, the pattern every C++ plugin follows. Hidden visibility; only the entry
# symbol is exported.
add_library(vsp_test_throwing MODULE throwing.cpp)
target_link_libraries(vsp_test_throwing PRIVATE faceover::abi faceover_build_flags)
set_target_properties(vsp_test_throwing PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# -fno-gnu-unique: without it, function-local statics of inline templates (inside
# libstdc++, e.g. std::to_string) are exported as STB_GNU_UNIQUE despite hidden visibility.
target_compile_options(vsp_test_throwing PRIVATE -fno-gnu-unique)
target_link_options(vsp_test_throwing PRIVATE -Wl,-z,defs)
