dvrdiff_test(raycast SOURCES macrocells_test.cpp empty_space_test.cpp raycaster_test.cpp
  preintegrate_test.cpp
  DEPS dvrdiff::raycast dvrdiff::data)
