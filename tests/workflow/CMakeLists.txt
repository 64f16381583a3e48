dvrdiff_test(workflow SOURCES distribute_test.cpp DEPS dvrdiff::workflow Threads::Threads)
