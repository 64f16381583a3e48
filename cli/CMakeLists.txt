# cli: the dvrdiff command.
add_executable(dvrdiff main.cpp cmd_data.cpp cmd_info.cpp cmd_spec.cpp cmd_render.cpp cmd_compare.cpp exit_codes.cpp)
target_link_libraries(dvrdiff PRIVATE dvrdiff::dvrdiff CLI11::CLI11 dvrdiff_warnings)
target_include_directories(dvrdiff PRIVATE ${DVRDIFF_INCLUDE_ROOT})
