# fuzz: libFuzzer targets (DVRDIFF_BUILD_FUZZ, clang only). scripts/fuzz.sh configures a
# build tree with clang 14 and -fsanitize=fuzzer-no-link,address,undefined for every target,
# so the libraries under test carry coverage instrumentation; here only the fuzz drivers
# are linked with libFuzzer's main. make_seeds writes the seed corpora and dictionaries.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "DVRDIFF_BUILD_FUZZ needs clang (libFuzzer); use scripts/fuzz.sh, "
                      "or configure with -DCMAKE_CXX_COMPILER=clang++-14")
endif()

set(DVRDIFF_FUZZ_TARGETS)
function(dvrdiff_fuzzer name)
  cmake_parse_arguments(F "" "" "DEPS;SOURCES" ${ARGN})
  add_executable(${name}_fuzzer ${name}_fuzzer.cpp ${F_SOURCES})
  target_link_libraries(${name}_fuzzer PRIVATE ${F_DEPS} dvrdiff_warnings)
  target_include_directories(${name}_fuzzer PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
  target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
  set(DVRDIFF_FUZZ_TARGETS ${DVRDIFF_FUZZ_TARGETS} ${name}_fuzzer PARENT_SCOPE)
endfunction()

dvrdiff_fuzzer(nrrd DEPS dvrdiff::data ZLIB::ZLIB)
dvrdiff_fuzzer(raw DEPS dvrdiff::data)
dvrdiff_fuzzer(den DEPS dvrdiff::data)
dvrdiff_fuzzer(nifti DEPS dvrdiff::data)
dvrdiff_fuzzer(metaimage DEPS dvrdiff::data ZLIB::ZLIB)
dvrdiff_fuzzer(vti DEPS dvrdiff::data)
dvrdiff_fuzzer(spec DEPS dvrdiff::specs)
dvrdiff_fuzzer(exr DEPS dvrdiff::io)
dvrdiff_fuzzer(deep DEPS dvrdiff::io)
dvrdiff_fuzzer(png DEPS dvrdiff::io)
dvrdiff_fuzzer(study DEPS dvrdiff::workflow)

# The NIfTI, MetaImage and VTK seeds are written by the readers' test writers.
add_executable(make_seeds make_seeds.cpp volume_seeds.cpp
               ${PROJECT_SOURCE_DIR}/tests/data/volume_writers.cpp)
target_link_libraries(make_seeds PRIVATE dvrdiff::specs dvrdiff::data dvrdiff::io ZLIB::ZLIB
                                         dvrdiff_warnings)
target_include_directories(make_seeds PRIVATE ${PROJECT_SOURCE_DIR})
# The study seeds are the files of studies/, read where they are.
target_compile_definitions(make_seeds PRIVATE DVRDIFF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_custom_target(fuzzers DEPENDS ${DVRDIFF_FUZZ_TARGETS} make_seeds)
