# footprints: its issue has not landed yet; the target exists so the dependency order holds.
dvrdiff_module(footprints DEPS dvrdiff::core)
