# A study run over MPI ranks (mpiexec on this machine, oversubscribed) against one process.
if(DVRDIFF_WITH_MPI)
  add_test(NAME Mpi.StudyRunOverRanksWritesWhatOneProcessWrites
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/study_ranks.sh $<TARGET_FILE:dvrdiff> ${MPIEXEC_EXECUTABLE}
                   fig6 0.25 2 4 8)
  # Open MPI's own allocations outlive MPI_Finalize by design: not ours to report.
  set_tests_properties(Mpi.StudyRunOverRanksWritesWhatOneProcessWrites PROPERTIES LABELS e2e TIMEOUT 600
                       ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
else()
  message(STATUS "DVRDIFF_WITH_MPI is off: the MPI tests are skipped")
endif()
