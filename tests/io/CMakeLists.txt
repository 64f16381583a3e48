dvrdiff_test(io SOURCES exr_test.cpp deep_exr_test.cpp png_test.cpp inspect_test.cpp
  DEPS dvrdiff::io)
