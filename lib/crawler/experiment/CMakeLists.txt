find_package(TBB REQUIRED)
find_package(nlohmann_json REQUIRED)
# crawler_experiment: methods x trials in parallel (TBB), aggregation, summary, gnuplot figures.
crawler_add_library(experiment experiment.cpp config.cpp suite.cpp plot.cpp)
target_link_libraries(crawler_experiment PUBLIC crawler_learn crawler_io crawler_env nlohmann_json::nlohmann_json
                                         PRIVATE TBB::tbb crawler_core)

# crawler_experiment_mpi: the MPI transport (experiments shared among `mpirun` ranks), when
# CMake finds MPI (Debian libopenmpi-dev) and CRAWLER_MPI is on. Not in the sanitizer build:
# Open MPI's own allocations are reported as leaks there.
option(CRAWLER_MPI "Build the MPI transport of `crawler experiment` when MPI is found" ON)
if(CRAWLER_MPI AND NOT CRAWLER_SANITIZE)
  find_package(MPI COMPONENTS CXX QUIET)  # the C API, through the project's one language
  if(MPI_CXX_FOUND)
    # static: a part of the program (and its tests), not of the installed package
    add_library(crawler_experiment_mpi STATIC mpi_transport.cpp)
    target_link_libraries(crawler_experiment_mpi PUBLIC crawler_experiment PRIVATE MPI::MPI_CXX)
    target_compile_definitions(crawler_experiment_mpi INTERFACE CRAWLER_HAVE_MPI=1)
    crawler_warnings(crawler_experiment_mpi)
    message(STATUS "crawler: MPI transport for experiments (${MPI_CXX_LIBRARIES})")
  else()
    message(STATUS "crawler: no MPI found: `crawler experiment` runs in one process")
  endif()
endif()
