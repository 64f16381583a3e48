cmake_minimum_required(VERSION 3.25)
project(dvrdiff VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Direct volume rendering variants, compared at the image and the data level")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DVRDIFF_BUILD_TESTS "Build the test suite" ON)
option(DVRDIFF_BUILD_BENCH "Build the Google Benchmark suite" OFF)
option(DVRDIFF_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DVRDIFF_BUILD_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(DVRDIFF_BUILD_PYTHON "Build the Python module (needs pybind11-dev, python3-dev, python3-numpy)" ON)
option(DVRDIFF_WITH_MPI "Run study sweeps over MPI ranks under mpirun (needs libopenmpi-dev)" ON)

# Dependencies: Debian packages, found with find_package only.
find_package(glm REQUIRED)
find_package(embree 3 REQUIRED)
find_package(OpenEXR 3 REQUIRED)
find_package(Imath 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)
if(DVRDIFF_WITH_MPI)
  # Only the command links MPI (cli/mpi_transport.cpp); the libraries take a Transport.
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()
# Optional: VolPack (libvolpack1-dev) for the shear-warp peer engine.
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
find_package(VolPack)
# Optional: the Python module, with Debian's pybind11-dev and its interpreter /usr/bin/python3.
if(DVRDIFF_BUILD_PYTHON)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3 COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.10 CONFIG)
  if(NOT Python_FOUND OR NOT pybind11_FOUND)
    message(WARNING "The Python module is not built: pybind11 or Python's headers are missing "
                    "(scripts/install-deps.sh installs them); -DDVRDIFF_BUILD_PYTHON=OFF silences this")
    set(DVRDIFF_BUILD_PYTHON OFF)
  endif()
endif()

add_library(dvrdiff_warnings INTERFACE)
target_compile_options(dvrdiff_warnings INTERFACE
  $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-Wall -Wextra -Wpedantic>)
# No fused multiply-add anywhere: a kernel rounds the same on every CPU and instruction set
# (the SIMD kernels are checked bit for bit against their scalar forms).
add_compile_options($<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-ffp-contract=off>)
if(DVRDIFF_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # -Og -g1: the optimisations that keep code debuggable, and line tables only. Against -O0 -g
  # the suite runs about twice as fast and the build is no slower; against -O1 the build is
  # much faster (docs/robustness.md has the numbers). The sanitizers' reports keep file and
  # line, and asserts stay on (Debug).
  add_compile_options(-Og -g1)
endif()

include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/DvrdiffModule.cmake)

# Every include resolves from the repository root: #include "model/volume.hpp".
set(DVRDIFF_INCLUDE_ROOT ${CMAKE_CURRENT_SOURCE_DIR})

# Module dependency order (a module never includes one above it):
#   base -> model -> specs -> filters -> pipeline -> data, io, footprints -> raycast, splat, volpack
#   -> render -> metrics -> explain -> workflow -> cli, python   (docs/architecture.md)
add_subdirectory(base)
add_subdirectory(model)
add_subdirectory(specs)
add_subdirectory(filters)
add_subdirectory(pipeline)
add_subdirectory(data)
add_subdirectory(io)
add_subdirectory(footprints)
add_subdirectory(raycast)
add_subdirectory(splat)
if(VolPack_FOUND)
  add_subdirectory(volpack)
endif()
add_subdirectory(render)
add_subdirectory(metrics)
add_subdirectory(explain)
add_subdirectory(workflow)

add_library(dvrdiff_all INTERFACE)
target_link_libraries(dvrdiff_all INTERFACE
  dvrdiff::base dvrdiff::model dvrdiff::specs dvrdiff::filters dvrdiff::pipeline dvrdiff::data dvrdiff::io dvrdiff::footprints
  dvrdiff::raycast dvrdiff::splat dvrdiff::render dvrdiff::metrics dvrdiff::explain dvrdiff::workflow)
add_library(dvrdiff::dvrdiff ALIAS dvrdiff_all)

add_subdirectory(cli)

if(DVRDIFF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# The Python package (after the tests, whose CTest set-up it joins).
if(DVRDIFF_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(DVRDIFF_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(DVRDIFF_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

# Install and package: `cmake --install build --prefix P` installs the libraries, headers
# (P/include/dvrdiff/<module>/x.hpp), the dvrdiff command and the CMake package
# (P/lib/cmake/dvrdiff), so that another project does find_package(dvrdiff 0.1 REQUIRED).
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/DvrdiffPackage.cmake)

# API documentation: `cmake --build build --target doc` runs Debian's doxygen over the
# public headers when it is installed (build/doc/html/index.html); nothing else needs it.
find_package(Doxygen QUIET)
if(DOXYGEN_FOUND)
  set(DVRDIFF_DOXYGEN_INPUT "${CMAKE_CURRENT_SOURCE_DIR}/docs ${CMAKE_CURRENT_SOURCE_DIR}/CHANGELOG.md")
  string(APPEND DVRDIFF_DOXYGEN_INPUT " ${PROJECT_BINARY_DIR}/generated/base")
  foreach(module IN LISTS DVRDIFF_MODULES)
    string(APPEND DVRDIFF_DOXYGEN_INPUT " ${CMAKE_CURRENT_SOURCE_DIR}/${module}")
  endforeach()
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/cmake/Doxyfile.in ${PROJECT_BINARY_DIR}/Doxyfile @ONLY)
  add_custom_target(doc
    COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/doc
    COMMAND ${DOXYGEN_EXECUTABLE} ${PROJECT_BINARY_DIR}/Doxyfile
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
    COMMENT "API documentation (doxygen) in ${PROJECT_BINARY_DIR}/doc/html" VERBATIM)
endif()
