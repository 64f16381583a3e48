# metrics: its issue has not landed yet; the target exists so the dependency order holds.
dvrdiff_module(metrics DEPS dvrdiff::core dvrdiff::render)
