dvrdiff_test(render SOURCES render_test.cpp renderer_test.cpp advice_test.cpp DEPS dvrdiff::render)
