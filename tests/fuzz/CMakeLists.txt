# Fuzz targets (issue 15, docs/reliability.md). Each <name>_fuzz.cpp defines
# LLVMFuzzerTestOneInput for one parser. Always built: fuzz_replay_<name>, a GoogleTest
# that replays corpus/<name>/ and crashes/<name>/ (any compiler, in CI). With clang and
# -DFACEOVER_FUZZ=ON (scripts/fuzz does this in build-fuzz/): fuzz_<name>, the libFuzzer
# binary (the whole build is then instrumented with -fsanitize=fuzzer-no-link,address,undefined).
option(FACEOVER_FUZZ "Build the libFuzzer binaries (clang only)" OFF)

# name | gtest case | libraries (one or more, "|"-separated)
set(_fuzz_targets
  "fap|Fap|faceover::anim"
  "markup|Markup|faceover::model"
  "wfm|Wfm|faceover::anim"
  "camera_spec|CameraSpec|faceover::capture"
  "timecode|Timecode|faceover::support"
  "track_csv|TrackCsv|faceover::anim"
  "profile|ActorProfile|faceover::tracker"
  "package|AvatarPackage|faceover::model|faceover::mpeg4"
  "mesh|AvatarMesh|faceover::model|faceover::mpeg4"
  "param|ParamValue|faceover_plugin_core")
foreach(entry ${_fuzz_targets})
  string(REPLACE "|" ";" parts "${entry}")
  list(GET parts 0 name)
  list(GET parts 1 case)
  list(SUBLIST parts 2 -1 libs)
  faceover_test(fuzz_replay_${name} SOURCES fuzz_replay.cpp ${name}_fuzz.cpp LIBS ${libs} faceover::support)
  target_compile_definitions(fuzz_replay_${name} PRIVATE FUZZ_NAME=${case} FUZZ_NAME_STRING="${name}")
  if(FACEOVER_FUZZ)
    add_executable(fuzz_${name} ${name}_fuzz.cpp)
    target_link_libraries(fuzz_${name} PRIVATE faceover_build_flags ${libs} faceover::support)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()
