dvrdiff_test(cli SOURCES cli_test.cpp compare_test.cpp study_test.cpp accuracy_test.cpp LABEL e2e DEPS dvrdiff::dvrdiff)
add_dependencies(cli_test dvrdiff)
