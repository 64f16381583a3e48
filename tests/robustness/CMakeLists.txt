# Bad input and hard cases at the boundary (docs/robustness.md): bad volume files, bad
# specs, unwritable outputs and output folders, a full disk and interrupted renders,
# comparisons and studies through the dvrdiff command (e2e); the fuzzers' findings and
# non-finite voxels as tests of the libraries (unit).
dvrdiff_test(robustness LABEL e2e
  SOURCES volume_input_test.cpp spec_input_test.cpp output_test.cpp output_folder_test.cpp
  DEPS ZLIB::ZLIB)
add_dependencies(robustness_test dvrdiff)
dvrdiff_test(robustness_unit LABEL unit
  SOURCES fuzz_regressions_test.cpp nonfinite_render_test.cpp record_limit_test.cpp
  DEPS dvrdiff::dvrdiff ZLIB::ZLIB)
