# splat: the object-order engine (visibility orders, coherent projection, Gaussian splatting).
dvrdiff_module(splat
  SOURCES visibility.cpp engine.cpp coherent_projection.cpp gaussian_splatting.cpp splat.cpp
  DEPS dvrdiff::core dvrdiff::footprints TBB::tbb)
