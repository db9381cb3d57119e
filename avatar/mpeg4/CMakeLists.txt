# faceover::mpeg4 — MPEG-4 Face Animation tables (FAPs, FDPs, FAPU), the project's own data.
faceover_library(faceover_mpeg4 ALIAS faceover::mpeg4
  SOURCES src/fdp.cpp src/fap.cpp src/fapu.cpp
  PUBLIC_LIBS faceover::support Eigen3::Eigen)
