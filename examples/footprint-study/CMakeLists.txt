# A study built against an installed dvrdiff:
#   cmake -S examples/footprint-study -B /tmp/fs -DCMAKE_PREFIX_PATH=<dvrdiff prefix>
#   cmake --build /tmp/fs && /tmp/fs/footprint-study
cmake_minimum_required(VERSION 3.25)
project(footprint_study VERSION 0.1.0 LANGUAGES CXX)

find_package(dvrdiff 0.1 REQUIRED COMPONENTS footprints)

add_executable(footprint-study footprint_study.cpp)
target_link_libraries(footprint-study PRIVATE dvrdiff::footprints)
