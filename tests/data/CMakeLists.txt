dvrdiff_test(data SOURCES generators_test.cpp nrrd_test.cpp nrrd_teem_test.cpp readers_test.cpp
  samples_test.cpp nifti_test.cpp metaimage_test.cpp vti_test.cpp volume_writers.cpp
  DEPS dvrdiff::data ZLIB::ZLIB)
