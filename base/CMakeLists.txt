# base: what every room stands on. Errors and exit codes, enum tables, the JSON reader,
# atomic files, vector arithmetic on GLM, the exactly rounded lane arithmetic, file magic.
dvrdiff_module(base
  SOURCES error.cpp enum_table.cpp json_reader.cpp atomic_file.cpp lane_math.cpp
  DEPS nlohmann_json::nlohmann_json glm::glm)

# base/version.hpp is generated from the project version.
configure_file(version.hpp.in ${PROJECT_BINARY_DIR}/generated/base/version.hpp @ONLY)
target_include_directories(dvrdiff_base PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
