# render: one entry point over both engines.
dvrdiff_module(render SOURCES render.cpp renderer.cpp advice.cpp bricks.cpp DEPS dvrdiff::raycast dvrdiff::splat dvrdiff::data)
if(TARGET dvrdiff_volpack)
  target_link_libraries(dvrdiff_render PUBLIC dvrdiff::volpack)
endif()
