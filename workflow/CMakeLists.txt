# workflow: what the commands run, as library calls: compare runs (inputs loaded or rendered
# with planned records, maps, metrics.json, report), comparison studies, accuracy sweeps, the
# study files and the built-in studies of studies/ (embedded as string literals).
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
dvrdiff_module(workflow
  SOURCES compare.cpp study.cpp distribute.cpp accuracy.cpp study_file.cpp data_fit.cpp memory_limit.cpp
          output_names.cpp progress.cpp bricks.cpp ${DVRDIFF_STUDIES_CPP} ${DVRDIFF_ACCURACY_STUDIES_CPP}
  DEPS dvrdiff::explain dvrdiff::metrics dvrdiff::render dvrdiff::io dvrdiff::data dvrdiff::pipeline TBB::tbb)
