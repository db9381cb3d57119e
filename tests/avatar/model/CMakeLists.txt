# Tests of faceover::model: one file per avatar/model/src/*.cpp, plus the CLI
# (faceover_avatar_test.cpp for tools/faceover_avatar.cpp). test_heads.h holds the
# shared fixtures (the generic head, a known deformation).
faceover_test(faceover_model_test
  SOURCES
    head_test.cpp
    generic_head_test.cpp
    markup_test.cpp
    features_test.cpp
    conform_test.cpp
    texture_test.cpp
    package_test.cpp
    view_test.cpp
    synthetic_test.cpp
    build_test.cpp
    faceover_avatar_test.cpp
  LIBS faceover::model faceover::mpeg4 faceover::colour ${OpenCV_LIBS} OpenEXR::OpenEXR nlohmann_json::nlohmann_json)
add_dependencies(faceover_model_test faceover-avatar)
