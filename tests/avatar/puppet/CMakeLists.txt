# Tests of faceover::puppet: one file per avatar/puppet/src/*.cpp.
faceover_test(puppet_test
  SOURCES weights_test.cpp pose_test.cpp deformer_test.cpp gpu_deformation_test.cpp player_test.cpp
  LIBS faceover::puppet faceover::model faceover::anim faceover::mpeg4 ${OpenCV_LIBS})
# The cap12 player test runs the real faceover-track and faceover-animate.
add_dependencies(puppet_test faceover-track faceover-animate)
