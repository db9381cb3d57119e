# Unit tests of faceover::host (one file per host_sdk_stub/host/src/*.cpp), plus the
# ABI layout pin (abi_layout_test.cpp: the header has no source of its own).
faceover_test(host_test
  SOURCES
    abi_layout_test.cpp
    logger_test.cpp
    plugin_loader_test.cpp
    params_test.cpp
    clock_test.cpp
    image_test.cpp
    layer_test.cpp
    display_lut_test.cpp
    output_workers_test.cpp
    composite_test.cpp
    plate_lut_test.cpp
    plate_test.cpp
    exr_output_test.cpp
    sidecar_test.cpp
    options_test.cpp
    session_test.cpp
  LIBS faceover::host ${OpenCV_LIBS} OpenEXR::OpenEXR Imath::Imath nlohmann_json::nlohmann_json Threads::Threads)
# The test plugins are loaded by path; building this test builds them.
use_vsp_test_plugins(host_test)
