dvrdiff_test(filters SOURCES filters_test.cpp reconstruct_test.cpp DEPS dvrdiff::filters)
