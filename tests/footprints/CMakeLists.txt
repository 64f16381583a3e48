dvrdiff_test(footprints SOURCES footprint_test.cpp table_test.cpp ewa_test.cpp cell_projection_test.cpp
  DEPS dvrdiff::footprints)
