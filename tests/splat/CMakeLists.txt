dvrdiff_test(splat SOURCES coherent_projection_test.cpp gaussian_splatting_test.cpp ewa_splatting_test.cpp pipeline_test.cpp
    skipping_test.cpp opacity_precision_test.cpp
    ray_comparison_test.cpp
  DEPS dvrdiff::splat dvrdiff::raycast dvrdiff::data)

# The object-order engine's hard cases (ctest -L stability).
dvrdiff_test(splat_stability LABEL stability SOURCES splat_stability_test.cpp
  DEPS dvrdiff::splat dvrdiff::data)
