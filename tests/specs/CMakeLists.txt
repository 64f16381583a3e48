dvrdiff_test(spec SOURCES spec_test.cpp spec_keys_test.cpp volume_format_test.cpp enum_table_test.cpp DEPS dvrdiff::specs)
