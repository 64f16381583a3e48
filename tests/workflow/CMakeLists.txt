dvrdiff_test(workflow SOURCES distribute_test.cpp render_ranks_test.cpp record_bands_test.cpp DEPS dvrdiff::workflow Threads::Threads)
