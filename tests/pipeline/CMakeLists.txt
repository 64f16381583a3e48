dvrdiff_test(pipeline SOURCES classify_test.cpp shading_test.cpp plan_test.cpp
  DEPS dvrdiff::pipeline)
