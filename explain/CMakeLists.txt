# explain: which spec items make two renderings differ, and how much of it each (Shapley).
dvrdiff_module(explain
  SOURCES groups.cpp explain.cpp evaluate.cpp format.cpp folder.cpp
  DEPS dvrdiff::specs dvrdiff::io dvrdiff::render dvrdiff::metrics)
