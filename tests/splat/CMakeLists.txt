dvrdiff_test(splat SOURCES coherent_projection_test.cpp gaussian_splatting_test.cpp
  DEPS dvrdiff::splat dvrdiff::raycast dvrdiff::data)
