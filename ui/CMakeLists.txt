# faceover-studio: the operator's application (Qt 6 Widgets): actor mark-up, avatar
# build, per-actor calibration, per-AU overrides, live monitor. The screens live in a
# library (faceover::studio) so the QTests drive the same widgets the application shows.
find_package(Qt6 6.4 REQUIRED COMPONENTS Widgets)
set(CMAKE_AUTOMOC ON)
faceover_library(faceover_studio ALIAS faceover::studio
  SOURCES src/markup_document.cpp src/markup_view.cpp src/markup_page.cpp
          src/build_page.cpp src/avatar_preview.cpp
          src/tracking_session.cpp src/plots.cpp src/calibration_page.cpp
          src/overrides_page.cpp src/monitor_page.cpp src/main_window.cpp
          src/images.cpp src/operator_line.cpp
          include/faceover/studio/markup_document.h include/faceover/studio/markup_view.h
          include/faceover/studio/markup_page.h include/faceover/studio/build_page.h
          include/faceover/studio/avatar_preview.h include/faceover/studio/tracking_session.h
          include/faceover/studio/plots.h include/faceover/studio/calibration_page.h
          include/faceover/studio/overrides_page.h include/faceover/studio/monitor_page.h
          include/faceover/studio/main_window.h include/faceover/studio/operator_line.h
  PUBLIC_LIBS Qt6::Widgets faceover::model faceover::puppet faceover::render faceover::tracker faceover::capture
              faceover::anim faceover::colour faceover::support
  PRIVATE_LIBS opencv_core opencv_imgproc opencv_imgcodecs Threads::Threads)
set_target_properties(faceover_studio PROPERTIES AUTOMOC ON)

faceover_executable(faceover-studio SOURCES app/main.cpp LIBS faceover::studio)
