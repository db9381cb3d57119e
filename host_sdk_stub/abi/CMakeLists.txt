# The C ABI: a header-only interface target. Both the host and every plugin use it;
# nothing else crosses the boundary.
add_library(faceover_abi INTERFACE)
add_library(faceover::abi ALIAS faceover_abi)
target_include_directories(faceover_abi INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
