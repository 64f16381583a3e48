# cli: the dvrdiff command.
file(GLOB DVRDIFF_STUDY_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/studies/*.json)
set(DVRDIFF_STUDIES_CPP ${CMAKE_CURRENT_BINARY_DIR}/studies_embedded.cpp)
add_custom_command(OUTPUT ${DVRDIFF_STUDIES_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${DVRDIFF_STUDIES_CPP} "-DFILES=${DVRDIFF_STUDY_FILES}"
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedStudies.cmake
  DEPENDS ${DVRDIFF_STUDY_FILES} ${PROJECT_SOURCE_DIR}/cmake/EmbedStudies.cmake
  COMMENT "Embedding the study files of studies/" VERBATIM)
# The accuracy studies of studies/accuracy/, the same way, as embedded_accuracy_studies().
file(GLOB DVRDIFF_ACCURACY_STUDY_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/studies/accuracy/*.json)
set(DVRDIFF_ACCURACY_STUDIES_CPP ${CMAKE_CURRENT_BINARY_DIR}/accuracy_studies_embedded.cpp)
add_custom_command(OUTPUT ${DVRDIFF_ACCURACY_STUDIES_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${DVRDIFF_ACCURACY_STUDIES_CPP} "-DFILES=${DVRDIFF_ACCURACY_STUDY_FILES}"
          -DFUNCTION=embedded_accuracy_studies -P ${PROJECT_SOURCE_DIR}/cmake/EmbedStudies.cmake
  DEPENDS ${DVRDIFF_ACCURACY_STUDY_FILES} ${PROJECT_SOURCE_DIR}/cmake/EmbedStudies.cmake
  COMMENT "Embedding the accuracy studies of studies/accuracy/" VERBATIM)
add_executable(dvrdiff main.cpp cmd_data.cpp cmd_info.cpp cmd_spec.cpp cmd_render.cpp cmd_compare.cpp cmd_explain.cpp
  study_file.cpp
  cmd_study.cpp exit_codes.cpp memory_limit.cpp output_names.cpp data_fit.cpp progress.cpp ${DVRDIFF_STUDIES_CPP}
  cmd_accuracy.cpp ${DVRDIFF_ACCURACY_STUDIES_CPP})
target_link_libraries(dvrdiff PRIVATE dvrdiff::dvrdiff CLI11::CLI11 dvrdiff_warnings)
target_include_directories(dvrdiff PRIVATE ${DVRDIFF_INCLUDE_ROOT})
