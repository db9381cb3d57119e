# faceover::host — the stub host's library: plugin loading and version negotiation,
# parameter validation, the tick clock, background plates, the linear "over",
# OpenEXR and JSON-lines output, and the run loop vshost drives. docs/vshost.md.
faceover_library(faceover_host ALIAS faceover::host
  SOURCES
    src/logger.cpp
    src/plugin_loader.cpp
    src/params.cpp
    src/clock.cpp
    src/image.cpp
    src/layer.cpp
    src/display_lut.cpp
    src/output_workers.cpp
    src/plate_lut.cpp
    src/plate.cpp
    src/composite.cpp
    src/exr_output.cpp
    src/sidecar.cpp
    src/options.cpp
    src/session.cpp
  PUBLIC_LIBS faceover::abi faceover::boundary faceover::support faceover::colour Imath::Imath
  PRIVATE_LIBS ${OpenCV_LIBS} OpenEXR::OpenEXR nlohmann_json::nlohmann_json
               ${CMAKE_DL_LIBS} Threads::Threads)
