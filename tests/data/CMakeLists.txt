dvrdiff_test(data SOURCES generators_test.cpp nrrd_test.cpp nrrd_teem_test.cpp readers_test.cpp
  DEPS dvrdiff::data)
