faceover_test(faceover_mpeg4_tests
  SOURCES fdp_test.cpp fap_test.cpp fapu_test.cpp
  LIBS faceover::mpeg4)
