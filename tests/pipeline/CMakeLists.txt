dvrdiff_test(pipeline SOURCES filters_test.cpp reconstruct_test.cpp classify_test.cpp shading_test.cpp plan_test.cpp
  DEPS dvrdiff::pipeline)
