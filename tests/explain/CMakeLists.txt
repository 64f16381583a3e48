# tests/explain: Shapley values against their defining properties (additivity, a dummy item,
# one group, disjoint effects), merging of intermediates that do not resolve, the render
# cache; and dvrdiff explain end to end.
dvrdiff_test(explain SOURCES explain_test.cpp DEPS dvrdiff::explain)
