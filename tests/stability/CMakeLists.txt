# The numerical stability suite (ctest -L stability): edge cases of compositing, ray and
# polygon geometry, splat sizes, classification and data ranges, and bit-identical output
# for any thread count, all against exact values where they exist. Small images: the whole
# suite runs in well under 30 s in Release.
dvrdiff_test(stability LABEL stability
  SOURCES composite_stability_test.cpp geometry_stability_test.cpp splat_stability_test.cpp
          classify_stability_test.cpp determinism_test.cpp
  DEPS dvrdiff::dvrdiff)
add_dependencies(stability_test dvrdiff)  # Determinism.CoversEveryPresetTheCommandLists runs it
