# faceover::model — facial modelling (paper §2): the generic head, photo mark-up,
# 3-D feature points, RBF conformance, pelted texture, avatar packages.
faceover_library(faceover_model ALIAS faceover::model
  SOURCES src/head.cpp src/generic_head.cpp
  PUBLIC_LIBS faceover::render faceover::support glm::glm
  PRIVATE_LIBS faceover::colour Eigen3::Eigen ${OpenCV_LIBS} nlohmann_json::nlohmann_json OpenEXR::OpenEXR assimp::assimp)
