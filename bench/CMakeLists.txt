# Google Benchmark suite (DVRDIFF_BUILD_BENCH=ON). Run Release builds; each benchmark
# reports items per second and names its thread count.
find_package(benchmark REQUIRED)

add_executable(empty_space_bench empty_space_bench.cpp)
target_link_libraries(empty_space_bench PRIVATE dvrdiff::raycast benchmark::benchmark dvrdiff_warnings)

add_executable(render_bench render_bench.cpp)
target_link_libraries(render_bench PRIVATE dvrdiff::raycast dvrdiff::data benchmark::benchmark dvrdiff_warnings)

add_executable(splat_bench splat_bench.cpp)
target_link_libraries(splat_bench PRIVATE dvrdiff::splat dvrdiff::data benchmark::benchmark dvrdiff_warnings)

add_executable(kernels_bench kernels_bench.cpp)
target_link_libraries(kernels_bench PRIVATE dvrdiff::footprints dvrdiff::data benchmark::benchmark dvrdiff_warnings)

# Frames of every engine through render() (VolPack in-process when the build has it).
add_executable(engines_bench engines_bench.cpp)
target_link_libraries(engines_bench PRIVATE dvrdiff::render benchmark::benchmark dvrdiff_warnings)

add_executable(scaling_bench scaling_bench.cpp)
target_link_libraries(scaling_bench PRIVATE dvrdiff::render benchmark::benchmark dvrdiff_warnings)
