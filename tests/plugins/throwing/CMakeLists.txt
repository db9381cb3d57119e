# Test plugin 'throwing' (C++): its process() throws inside and catches at the
# boundary, the pattern every C++ plugin follows. Hidden visibility; only the entry
# symbol is exported.
add_library(vsp_test_throwing MODULE throwing.cpp)
target_link_libraries(vsp_test_throwing PRIVATE faceover::abi faceover_build_flags)
set_target_properties(vsp_test_throwing PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# A version script as well as hidden visibility: see exports.map for why.
target_link_options(vsp_test_throwing PRIVATE -Wl,-z,defs -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/exports.map)
set_target_properties(vsp_test_throwing PROPERTIES LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/exports.map)
