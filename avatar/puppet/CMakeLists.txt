# faceover::puppet — the facial animation engine (paper §3.2.5): puppetry weights from a
# head, FAP frames -> poses in the avatar's FAPU, per-tick deformation of the avatar.
# Depends on the head (model), the FAP tables (mpeg4) and the chain's output types
# (anim's FapFrame / FapFileFrame); never on the tracker or the camera.
faceover_library(faceover_puppet ALIAS faceover::puppet
  SOURCES src/weights.cpp src/pose.cpp src/deformer.cpp src/gpu_deformation.cpp src/player.cpp
  PUBLIC_LIBS faceover::model faceover::render faceover::anim faceover::mpeg4 faceover::colour faceover::support glm::glm
  PRIVATE_LIBS Eigen3::Eigen ${OpenCV_LIBS})
