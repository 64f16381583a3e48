# raycast: the image-order engine. So far the macrocells and the Embree empty-space bounds.
dvrdiff_module(raycast
  SOURCES macrocells.cpp empty_space.cpp
  DEPS dvrdiff::core embree TBB::tbb)
