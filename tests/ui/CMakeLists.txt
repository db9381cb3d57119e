# faceover-studio's QTests, one binary per screen, one ctest per test function, all
# under QT_QPA_PLATFORM=offscreen. Each test renders its screen to a PNG under
# ${CMAKE_CURRENT_BINARY_DIR}/screenshots (docs/operator-guide.md shows them).
find_package(Qt6 6.4 REQUIRED COMPONENTS Test)
set(STUDIO_DATA ${CMAKE_CURRENT_BINARY_DIR}/data)
set(STUDIO_SHOTS ${CMAKE_CURRENT_BINARY_DIR}/screenshots)

# Test photos with a known mark-up: the generic head, photographed front and side by the
# project's own tool (no real front + profile pair of one person is available).
add_test(NAME StudioFixture.Photos
  COMMAND sh -c "$<TARGET_FILE:faceover-avatar> default --out ${STUDIO_DATA}/generic && $<TARGET_FILE:faceover-avatar> photograph ${STUDIO_DATA}/generic --out ${STUDIO_DATA}/photos")
set_tests_properties(StudioFixture.Photos PROPERTIES FIXTURES_SETUP studio_photos TIMEOUT 300)

function(studio_qtest target)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;FUNCTIONS;FIXTURES;LOCKS" ${ARGN})
  add_executable(${target} ${ARG_SOURCES})
  set_target_properties(${target} PROPERTIES AUTOMOC ON)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests/tracker/capture)
  target_link_libraries(${target} PRIVATE faceover_build_flags faceover::studio Qt6::Test nlohmann_json::nlohmann_json
                        opencv_videoio opencv_imgcodecs ${CMAKE_DL_LIBS})
  target_compile_definitions(${target} PRIVATE
    FACEOVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FACEOVER_BINARY_DIR="${PROJECT_BINARY_DIR}"
    FACEOVER_DATA_CACHE="${PROJECT_SOURCE_DIR}/.cache" STUDIO_DATA="${STUDIO_DATA}" STUDIO_SHOTS="${STUDIO_SHOTS}"
    FACEOVER_PLUGIN_PATH="$<TARGET_FILE:faceover_plugin>")
  add_dependencies(${target} faceover-avatar faceover-track faceover_plugin)
  foreach(fn ${ARG_FUNCTIONS})
    add_test(NAME ${ARG_NAME}.${fn} COMMAND ${target} ${fn})
    set_tests_properties(${ARG_NAME}.${fn} PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT 300)
    if(ARG_LOCKS)
      set_tests_properties(${ARG_NAME}.${fn} PROPERTIES RESOURCE_LOCK "${ARG_LOCKS}")
    endif()
    if(ARG_FIXTURES)
      set_tests_properties(${ARG_NAME}.${fn} PROPERTIES FIXTURES_REQUIRED "${ARG_FIXTURES}")
    endif()
  endforeach()
endfunction()

studio_qtest(studio_markup_page_test NAME StudioMarkup SOURCES markup_page_test.cpp
  FUNCTIONS placeDragScaleUndoSaveReloadIdentical autoGuessFrontFindsTheEyes badInputKeepsTheWork
  FIXTURES studio_photos)
studio_qtest(studio_build_page_test NAME StudioBuild SOURCES build_page_test.cpp
  FUNCTIONS buildReaches100AndSavesAPackage cancelStopsTheBuildAndWritesNothing markupWithAMissingPointIsRefused
            cancelInsideTheTextureStageReturnsWithinAFractionOfIt
  FIXTURES studio_photos)
studio_qtest(studio_calibration_page_test NAME StudioCalibration SOURCES calibration_page_test.cpp
  FUNCTIONS calibrateOnCap12ThenFaceoverTrackUsesTheSameThresholds cameraFailingMidCalibrationKeepsTheCalibration
            otherVersionOrDamagedProfilesAreRefused mouthThresholdWrittenByTheAppChangesTheTrackersAuState
            au26EditorFollowsTheTrackersLoweredCalibrationUnlessTyped
  LOCKS gvcp_discovery_port)
studio_qtest(studio_overrides_page_test NAME StudioOverrides SOURCES overrides_page_test.cpp
  FUNCTIONS muteAu26WrittenByTheAppSilencesOpenJawInThePlugin firDelayShownBesideTheSetting
            profileAndOverridesAreOneWriteAFailedOverrideStepKeepsTheOldFile)
# It drives the real faceover.so over the C ABI, so it is the one studio test that sees vsp_plugin.h.
target_link_libraries(studio_overrides_page_test PRIVATE faceover::abi)
studio_qtest(studio_monitor_page_test NAME StudioMonitor SOURCES monitor_page_test.cpp
  FUNCTIONS monitorFollowsTheCameraAndMovesTheAvatar previewMouthOpensOnHandMarkedOpenFrames
  FIXTURES studio_photos)
studio_qtest(studio_tracking_session_test NAME StudioTrackingSession SOURCES tracking_session_test.cpp
  FUNCTIONS templateMovedAndMovedBackIsTheColdStartsTemplate)
