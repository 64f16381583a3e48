dvrdiff_test(core SOURCES volume_test.cpp enum_table_test.cpp sample_records_test.cpp spec_test.cpp
  filters_test.cpp reconstruct_test.cpp classify_test.cpp atomic_file_test.cpp volume_format_test.cpp
  shading_test.cpp lane_math_test.cpp
  DEPS dvrdiff::core)
