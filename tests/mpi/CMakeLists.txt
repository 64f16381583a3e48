# A study run, an accuracy sweep and a brick-parallel render over MPI ranks (mpiexec on this
# machine, oversubscribed) against one process.
if(DVRDIFF_WITH_MPI)
  add_test(NAME Mpi.StudyRunOverRanksWritesWhatOneProcessWrites
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/study_ranks.sh $<TARGET_FILE:dvrdiff> ${MPIEXEC_EXECUTABLE}
                   fig6 0.25 2 4 8)
  # Open MPI's own allocations outlive MPI_Finalize by design, many of them in plugins it has
  # unloaded by then (LeakSanitizer sees "<unknown module>", so no suppression can name them):
  # leak checking is off for this test alone. The code it runs is leak-checked elsewhere:
  # run_items over thread ranks (Distribute.*) and every study run of one process.
  set_tests_properties(Mpi.StudyRunOverRanksWritesWhatOneProcessWrites PROPERTIES LABELS e2e TIMEOUT 600
                       ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1:strict_string_checks=1")
  add_test(NAME Mpi.StudyAccuracyOverRanksGivesTheRowsOfOneProcess
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/accuracy_ranks.sh $<TARGET_FILE:dvrdiff> ${MPIEXEC_EXECUTABLE}
                   /usr/bin/python3 2 3 5)
  set_tests_properties(Mpi.StudyAccuracyOverRanksGivesTheRowsOfOneProcess PROPERTIES LABELS e2e TIMEOUT 600
                       ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1:strict_string_checks=1")
  add_test(NAME Mpi.RenderOverRanksGivesTheWholeRender
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/render_ranks.sh $<TARGET_FILE:dvrdiff> ${MPIEXEC_EXECUTABLE}
                   /usr/bin/python3 2 3 4 8)
  set_tests_properties(Mpi.RenderOverRanksGivesTheWholeRender PROPERTIES LABELS e2e TIMEOUT 600
                       ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1:strict_string_checks=1")
else()
  message(STATUS "DVRDIFF_WITH_MPI is off: the MPI tests are skipped")
endif()
