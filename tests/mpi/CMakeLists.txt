# `mpirun -np 2 crawler experiment` gives the same bytes as one process (tests/mpi/run.sh).
# Only with the MPI transport built and mpirun on the PATH.
find_program(CRAWLER_MPIRUN mpirun)
if(TARGET crawler_experiment_mpi AND TARGET crawler AND CRAWLER_MPIRUN)
  add_test(NAME mpi_experiment_matches_one_process
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run.sh $<TARGET_FILE:crawler>
                   ${PROJECT_BINARY_DIR}/mpi_test)
  set_tests_properties(mpi_experiment_matches_one_process PROPERTIES TIMEOUT 300)
endif()
