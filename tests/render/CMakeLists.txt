dvrdiff_test(render SOURCES render_test.cpp renderer_test.cpp advice_test.cpp gradient_floor_test.cpp bricks_test.cpp DEPS dvrdiff::render)
