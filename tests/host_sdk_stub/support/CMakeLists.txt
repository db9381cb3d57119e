faceover_test(support_test SOURCES timecode_test.cpp atomic_file_test.cpp image_test.cpp read_file_test.cpp LIBS faceover::support OpenEXR::OpenEXR)
