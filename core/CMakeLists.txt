# core: volumes, specs and presets, enum tables, images, sample records.
dvrdiff_module(core
  SOURCES error.cpp enum_table.cpp spec_reads.cpp volume.cpp volume_spec.cpp image.cpp sample_records.cpp
    atomic_file.cpp json_reader.cpp spec.cpp spec_parse.cpp spec_emit.cpp spec_reference.cpp presets.cpp
    filters.cpp tmf_kernels.cpp reconstruct.cpp
    classify.cpp composite.cpp preintegrate.cpp shading.cpp camera.cpp frame.cpp plan.cpp volume_sampler.cpp
    lane_math.cpp
  DEPS nlohmann_json::nlohmann_json glm::glm TBB::tbb)

# core/version.hpp is generated from the project version.
configure_file(version.hpp.in ${PROJECT_BINARY_DIR}/generated/core/version.hpp @ONLY)
target_include_directories(dvrdiff_core PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
