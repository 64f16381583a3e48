# splat: the object-order engine (visibility orders, coherent projection).
dvrdiff_module(splat
  SOURCES visibility.cpp coherent_projection.cpp splat.cpp
  DEPS dvrdiff::core dvrdiff::footprints TBB::tbb)
