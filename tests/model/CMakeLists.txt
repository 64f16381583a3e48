dvrdiff_test(model SOURCES volume_test.cpp sample_records_test.cpp DEPS dvrdiff::model)
