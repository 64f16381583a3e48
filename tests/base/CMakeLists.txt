dvrdiff_test(base SOURCES atomic_file_test.cpp lane_math_test.cpp DEPS dvrdiff::base)
