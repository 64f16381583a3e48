# splat: the object-order engine (visibility orders, coherent projection, Gaussian splatting).
dvrdiff_module(splat
  SOURCES visibility.cpp engine.cpp coherent_projection.cpp gaussian_splatting.cpp splat.cpp
          every_splat_lanes.cpp
  DEPS dvrdiff::pipeline dvrdiff::footprints TBB::tbb)

# The every-splat lane kernels for AVX2, where the compiler targets x86-64 and takes -mavx2
# (no -mfma: a fused multiply-add would round differently from the baseline kernels).
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-mavx2 DVRDIFF_COMPILER_HAS_AVX2)
if(DVRDIFF_COMPILER_HAS_AVX2 AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  target_sources(dvrdiff_splat PRIVATE every_splat_lanes_avx2.cpp)
  set_source_files_properties(every_splat_lanes_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2")
  target_compile_definitions(dvrdiff_splat PRIVATE DVRDIFF_HAVE_AVX2_KERNELS)
endif()
