# One gtest binary per module, tests discovered by gtest_discover_tests and labelled
# (unit, stability, e2e) so that `ctest -L unit` runs one kind.
find_package(GTest REQUIRED)
include(GoogleTest)

# Where tests find their inputs and tools.
set(DVRDIFF_TEST_DEFINES
  DVRDIFF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  DVRDIFF_CLI_PATH="$<TARGET_FILE:dvrdiff>")

function(dvrdiff_test module)
  cmake_parse_arguments(T "" "LABEL" "SOURCES;DEPS" ${ARGN})
  if(NOT T_LABEL)
    set(T_LABEL unit)
  endif()
  set(target ${module}_test)
  add_executable(${target} ${T_SOURCES})
  target_link_libraries(${target} PRIVATE ${T_DEPS} GTest::gtest GTest::gtest_main dvrdiff_warnings)
  target_compile_definitions(${target} PRIVATE ${DVRDIFF_TEST_DEFINES})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  # The test code itself (fixtures, expectations) compiles at -O1 in Release; the libraries it
  # checks keep -O3, and without fast-math the optimisation level changes no floating-point
  # result. Rebuilding every test file took 169 s at -O3 and 133 s at -O1 on 2 cores.
  target_compile_options(${target} PRIVATE $<$<CONFIG:Release>:-O1>)
  gtest_discover_tests(${target} PROPERTIES LABELS ${T_LABEL} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(base)
add_subdirectory(model)
add_subdirectory(specs)
add_subdirectory(filters)
add_subdirectory(pipeline)
add_subdirectory(data)
add_subdirectory(io)
add_subdirectory(cli)
add_subdirectory(raycast)
add_subdirectory(footprints)
add_subdirectory(splat)
add_subdirectory(render)
if(TARGET dvrdiff_volpack)
  add_subdirectory(volpack)
endif()
add_subdirectory(metrics)
add_subdirectory(stability)
add_subdirectory(robustness)
add_subdirectory(package)
add_subdirectory(explain)
add_subdirectory(workflow)
add_subdirectory(mpi)
