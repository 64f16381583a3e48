# render: one entry point over both engines.
dvrdiff_module(render SOURCES render.cpp DEPS dvrdiff::raycast dvrdiff::splat dvrdiff::data)
