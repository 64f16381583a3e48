# tests/package: the generated spec reference and the folders' include order (unit), and the
# installed package as its users see it (e2e): install into a temporary prefix, build the
# examples and a consumer project out of tree with find_package(dvrdiff), run them.
dvrdiff_test(spec_reference SOURCES spec_reference_test.cpp DEPS dvrdiff::specs)
add_dependencies(spec_reference_test dvrdiff)

# The rooms include only rooms below them (reads the sources; links nothing of ours).
dvrdiff_test(layering SOURCES layering_test.cpp)

dvrdiff_test(package SOURCES package_test.cpp LABEL e2e DEPS dvrdiff::specs)
# `cmake --install` needs every installed target built first (the command links them all).
add_dependencies(package_test dvrdiff)
target_compile_definitions(package_test PRIVATE
  DVRDIFF_BINARY_DIR="${PROJECT_BINARY_DIR}"
  DVRDIFF_CMAKE_COMMAND="${CMAKE_COMMAND}"
  DVRDIFF_CMAKE_GENERATOR="${CMAKE_GENERATOR}"
  DVRDIFF_CXX_COMPILER="${CMAKE_CXX_COMPILER}"
  DVRDIFF_BUILD_TYPE="$<IF:$<BOOL:${CMAKE_BUILD_TYPE}>,${CMAKE_BUILD_TYPE},Release>")
