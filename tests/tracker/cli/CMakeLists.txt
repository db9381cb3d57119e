# faceover-track: the CSV format (csv_test) and the real binary end to end (main_test).
faceover_test(faceover_track_cli_test
  SOURCES csv_test.cpp main_test.cpp ${PROJECT_SOURCE_DIR}/tracker/cli/src/csv.cpp
  LIBS faceover::tracker opencv_imgproc opencv_videoio)
target_include_directories(faceover_track_cli_test PRIVATE ${PROJECT_SOURCE_DIR}/tracker/cli/src)
add_dependencies(faceover_track_cli_test faceover-track)
