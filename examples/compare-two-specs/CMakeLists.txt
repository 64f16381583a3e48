# Two renderings compared through the library, built against an installed dvrdiff:
#   cmake -S examples/compare-two-specs -B /tmp/cts -DCMAKE_PREFIX_PATH=<dvrdiff prefix>
#   cmake --build /tmp/cts && /tmp/cts/compare-two-specs levoy voltx --size 64
cmake_minimum_required(VERSION 3.25)
project(compare_two_specs VERSION 0.1.0 LANGUAGES CXX)

find_package(dvrdiff 0.1 REQUIRED)

add_executable(compare-two-specs compare_two_specs.cpp)
target_link_libraries(compare-two-specs PRIVATE dvrdiff::dvrdiff)
