# footprints: the footprint math as a library of its own (kernel line integrals, footprint
# tables and their error, EWA ellipses, cell-projection polygon decomposition).
dvrdiff_module(footprints
  SOURCES gaussian.cpp line_integral.cpp table.cpp ewa.cpp cell_projection.cpp splat_footprint.cpp
  DEPS dvrdiff::pipeline)
