# python: the dvrdiff Python package (docs/python.md). The compiled half, dvrdiff._core, is
# built with pybind11 against Debian's /usr/bin/python3 into build/python/dvrdiff/ beside the
# package's .py files, so that PYTHONPATH=build/python imports the build tree;
# `cmake --install` puts the package into that interpreter's site directory under the prefix
# (/usr/local/lib/python3.X/dist-packages for the prefix /usr/local).
set(DVRDIFF_PYTHON_DIR ${PROJECT_BINARY_DIR}/python/dvrdiff)
# NO_EXTRAS: no link-time optimisation of the bindings (the library they call is optimised
# already; LTO only slowed the link and warned of a bound it cannot prove).
pybind11_add_module(dvrdiff_python MODULE NO_EXTRAS
  module.cpp bind_spec.cpp bind_frame.cpp bind_compare.cpp bind_io.cpp bind_explain.cpp bind_workflow.cpp)
target_link_libraries(dvrdiff_python PRIVATE dvrdiff::dvrdiff dvrdiff_warnings)
target_include_directories(dvrdiff_python PRIVATE ${DVRDIFF_INCLUDE_ROOT})
set_target_properties(dvrdiff_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${DVRDIFF_PYTHON_DIR})

# The pure-Python files, copied beside the extension (configure_file reruns when one changes).
file(GLOB DVRDIFF_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dvrdiff/*.py)
foreach(source IN LISTS DVRDIFF_PYTHON_SOURCES)
  get_filename_component(name ${source} NAME)
  configure_file(${source} ${DVRDIFF_PYTHON_DIR}/${name} COPYONLY)
endforeach()

set(DVRDIFF_PYTHON_INSTALL_DIR
    lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages/dvrdiff
    CACHE STRING "Where cmake --install puts the Python package, relative to the prefix")
install(TARGETS dvrdiff_python LIBRARY DESTINATION ${DVRDIFF_PYTHON_INSTALL_DIR} COMPONENT python)
install(FILES ${DVRDIFF_PYTHON_SOURCES} DESTINATION ${DVRDIFF_PYTHON_INSTALL_DIR} COMPONENT python)

# The Python tests (pytest, Debian's python3-pytest), one CTest test per file, against the
# build tree's package and dvrdiff command. Under the sanitizers the interpreter is not
# instrumented: the sanitizer runtime and libstdc++ (which the interpreter does not load
# itself, and ASan's exception interceptor needs) are preloaded, and leak checking is off
# there, since every allocation of the interpreter would count as a leak at exit (the library's
# own code is leak-checked by the C++ tests).
if(DVRDIFF_BUILD_TESTS)
  set(env "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "DVRDIFF_BIN=$<TARGET_FILE:dvrdiff>"
          "PYTHONDONTWRITEBYTECODE=1")
  if(DVRDIFF_SANITIZE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                    OUTPUT_VARIABLE asan_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so
                    OUTPUT_VARIABLE cxx_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND env "LD_PRELOAD=${asan_runtime}:${cxx_runtime}"
         "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1:strict_string_checks=1")
  endif()
  file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(test IN LISTS tests)
    get_filename_component(name ${test} NAME_WE)
    add_test(NAME python.${name}
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    set_tests_properties(python.${name} PROPERTIES LABELS "unit;python" ENVIRONMENT "${env}")
  endforeach()
endif()

# The example notebook, executed so that it cannot rot (Debian's jupyter-nbconvert and
# python3-ipykernel; Release builds only: under the sanitizers the kernel process tree would
# need the runtime preloaded too, and the pytest files above cover the same bindings there).
if(DVRDIFF_BUILD_TESTS AND NOT DVRDIFF_SANITIZE)
  find_program(DVRDIFF_NBCONVERT jupyter-nbconvert)
  if(DVRDIFF_NBCONVERT)
    add_test(NAME python.notebook.compare-ray-and-splat
             COMMAND ${DVRDIFF_NBCONVERT} --to notebook --execute --ExecutePreprocessor.timeout=600
                     --output-dir ${CMAKE_CURRENT_BINARY_DIR}/notebooks
                     ${PROJECT_SOURCE_DIR}/examples/notebooks/compare-ray-and-splat.ipynb)
    set_tests_properties(python.notebook.compare-ray-and-splat PROPERTIES LABELS "e2e;python"
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYDEVD_DISABLE_FILE_VALIDATION=1")
  else()
    message(WARNING "jupyter-nbconvert not found: the example notebook is not tested "
                    "(scripts/install-deps.sh installs jupyter-nbconvert)")
  endif()
endif()
