# raycast: the image-order engine (sampling, ray caster) and the Embree empty-space bounds.
dvrdiff_module(raycast
  SOURCES macrocells.cpp empty_space.cpp sampling.cpp raycaster.cpp
  DEPS dvrdiff::pipeline embree TBB::tbb)
