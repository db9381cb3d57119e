# Tests of faceover::render (one file per avatar/render/src/*.cpp), headless on Mesa llvmpipe.
faceover_test(render_test
  SOURCES renderer_test.cpp outline_test.cpp face_deform_test.cpp contact_sheet_test.cpp simplify_test.cpp silhouette_test.cpp
  LIBS faceover::render faceover::colour faceover::support ${OpenCV_LIBS})
