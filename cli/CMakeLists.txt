# cli: the dvrdiff command: each cmd_*.cpp parses its arguments and calls the library.
add_executable(dvrdiff main.cpp cmd_data.cpp cmd_info.cpp cmd_spec.cpp cmd_render.cpp cmd_compare.cpp cmd_explain.cpp
  cmd_study.cpp cmd_accuracy.cpp options.cpp exit_codes.cpp launch.cpp)
if(DVRDIFF_WITH_MPI)
  target_sources(dvrdiff PRIVATE mpi_transport.cpp)
  target_link_libraries(dvrdiff PRIVATE MPI::MPI_CXX)
else()
  target_sources(dvrdiff PRIVATE no_mpi.cpp)
endif()
target_link_libraries(dvrdiff PRIVATE dvrdiff::dvrdiff CLI11::CLI11 dvrdiff_warnings)
target_include_directories(dvrdiff PRIVATE ${DVRDIFF_INCLUDE_ROOT})
