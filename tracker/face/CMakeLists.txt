# The face tracker of the Prometheus paper (§3.1) as a library: BGR frames in,
# Observations (eyes, pose, AUs) out. Takes cv::Mat frames; does not depend on capture.
faceover_library(faceover_tracker ALIAS faceover::tracker
  SOURCES
    src/skin.cpp
    src/eyes.cpp
    src/head.cpp
    src/pose.cpp
    src/mouth.cpp
    src/wrinkles.cpp
    src/brows.cpp
    src/profile.cpp
    src/tracker.cpp
    src/feedback.cpp
  PUBLIC_LIBS opencv_core opencv_objdetect
  PRIVATE_LIBS faceover::support opencv_imgproc opencv_imgcodecs opencv_calib3d nlohmann_json::nlohmann_json)
