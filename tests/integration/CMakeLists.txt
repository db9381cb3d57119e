# End-to-end tests: the real vshost binary run as a subprocess with the real test
# plugins (tests/plugins/), its EXR/JSONL/preview output read back independently.
faceover_test(integration_vshost_test
  SOURCES vshost_test.cpp
  LIBS faceover::colour ${OpenCV_LIBS} OpenEXR::OpenEXR Imath::Imath nlohmann_json::nlohmann_json
  PROPERTIES FIXTURES_REQUIRED test_footage)
add_dependencies(integration_vshost_test vshost)
use_vsp_test_plugins(integration_vshost_test)
target_compile_definitions(integration_vshost_test PRIVATE VSHOST_PATH="$<TARGET_FILE:vshost>")

# Faults of issue 15 through the real vshost with the test plugins and faceover.so.
faceover_test(integration_vshost_faults_test
  SOURCES vshost_faults_test.cpp
  LIBS opencv_core opencv_imgcodecs OpenEXR::OpenEXR Imath::Imath nlohmann_json::nlohmann_json)
add_dependencies(integration_vshost_faults_test vshost faceover_plugin)
use_vsp_test_plugins(integration_vshost_faults_test)
target_compile_definitions(integration_vshost_faults_test PRIVATE
  VSHOST_PATH="$<TARGET_FILE:vshost>"
  FACEOVER_PLUGIN_PATH="$<TARGET_FILE:faceover_plugin>")

# docs/reliability.md's bad-input catalogue: one ctest per row of its table.
faceover_test(integration_bad_input_catalogue_test SOURCES bad_input_catalogue_test.cpp)
add_dependencies(integration_bad_input_catalogue_test vshost faceover_plugin faceover-animate faceover-track)
use_vsp_test_plugins(integration_bad_input_catalogue_test)
target_compile_definitions(integration_bad_input_catalogue_test PRIVATE
  VSHOST_PATH="$<TARGET_FILE:vshost>"
  FACEOVER_PLUGIN_PATH="$<TARGET_FILE:faceover_plugin>"
  ANIMATE_PATH="$<TARGET_FILE:faceover-animate>"
  TRACK_PATH="$<TARGET_FILE:faceover-track>")

# Two actors (issue 15): two faceover instances in one vshost, each with its own camera
# (two files; the fake GigE camera and a file), profile and .fap. Holds the GVCP lock.
faceover_test(integration_vshost_two_actors_test
  SOURCES vshost_two_actors_test.cpp
  LIBS opencv_core opencv_imgproc opencv_imgcodecs nlohmann_json::nlohmann_json
  PROPERTIES RESOURCE_LOCK gvcp_discovery_port FIXTURES_REQUIRED test_footage)
add_dependencies(integration_vshost_two_actors_test vshost faceover_plugin)
target_compile_definitions(integration_vshost_two_actors_test PRIVATE
  VSHOST_PATH="$<TARGET_FILE:vshost>"
  FACEOVER_PLUGIN_PATH="$<TARGET_FILE:faceover_plugin>")
