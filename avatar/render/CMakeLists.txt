# faceover::render — headless EGL/GLES 3 renderer of textured meshes into float RGBA.
faceover_library(faceover_render ALIAS faceover::render
  SOURCES src/renderer.cpp
  PUBLIC_LIBS glm::glm
  PRIVATE_LIBS faceover::colour faceover::support PkgConfig::EGL PkgConfig::GLESV2 ${OpenCV_LIBS})
