# The evaluation's own measures (bench/tracker/reference) against hand-computed values.
if(FACEOVER_BUILD_BENCH)
  faceover_test(tracker_reference_test
    SOURCES measures_test.cpp
    LIBS faceover::tracker_reference faceover::support opencv_calib3d opencv_imgproc)
endif()
