# tests/explain: Shapley values against their defining properties (additivity, a dummy item,
# one group, disjoint effects), merging of intermediates that do not resolve, the render
# cache; and dvrdiff explain end to end.
dvrdiff_test(explain SOURCES explain_test.cpp DEPS dvrdiff::explain)
dvrdiff_test(explain_cli SOURCES explain_cli_test.cpp LABEL e2e DEPS dvrdiff::dvrdiff)
add_dependencies(explain_cli_test dvrdiff)
