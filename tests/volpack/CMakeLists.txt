dvrdiff_test(volpack SOURCES volpack_test.cpp DEPS dvrdiff::volpack dvrdiff::raycast dvrdiff::data)
