# filters: the reconstruction filters a spec names (nearest, tent, cubics, Teem's TMF family
# with its generated tables) and the reconstruction of values and gradients on the grid.
dvrdiff_module(filters
  SOURCES filters.cpp tmf_kernels.cpp reconstruct.cpp
  DEPS dvrdiff::specs)
