# faceover::render — headless EGL/GLES 3 renderer of textured meshes into float RGBA
# (faceover::ImageRGBA from support). renderer.cpp draws, outline.cpp finds the silhouette's outline and counts its coverage, gl_context.cpp sets up EGL and
# the shaders, face_deform.cpp poses a face in the vertex shader, contact_sheet.cpp tiles images, simplify.cpp thins dense meshes (meshoptimizer), silhouette.cpp finds the outline band; PNGs are written by faceover::colour.
faceover_library(faceover_render ALIAS faceover::render
  SOURCES src/renderer.cpp src/outline.cpp src/face_deform.cpp src/gl_context.cpp src/contact_sheet.cpp src/simplify.cpp src/silhouette.cpp
  PUBLIC_LIBS glm::glm faceover::support ${OpenCV_LIBS}  # cv::Mat in Renderer::render_pixels
  PRIVATE_LIBS PkgConfig::EGL PkgConfig::GLESV2 meshoptimizer::meshoptimizer)
