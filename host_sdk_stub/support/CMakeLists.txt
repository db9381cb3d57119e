# SDK support library: plain C++ with no third-party dependency, usable by every module
# (timecode arithmetic, atomic file writes, errors that name their source). It knows
# nothing of the ABI: the VspTimecode conversions are in faceover::boundary, which only
# the host and the plugin link, so no other module sees vsp_plugin.h.
faceover_library(faceover_support ALIAS faceover::support
  SOURCES src/timecode.cpp src/atomic_file.cpp src/image.cpp src/read_file.cpp)
