#include "crawler/experiment/mpi_transport.hpp"

#include <mpi.h>

#include <climits>
#include <cstdlib>
#include <stdexcept>

namespace crawler::experiment {

namespace {
constexpr int kRunsTag = 7101;
}

bool MpiTransport::launched() {
  // Open MPI's mpirun, MPICH / Hydra, Slurm's srun (PMI or PMIx)
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "SLURM_STEP_NUM_TASKS"})
    if (std::getenv(v)) return true;
  return false;
}

MpiTransport::MpiTransport() {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised && MPI_Init(nullptr, nullptr) != MPI_SUCCESS)
    throw std::runtime_error("MPI_Init failed");
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiTransport::~MpiTransport() {
  int finalised = 0;
  MPI_Finalized(&finalised);
  if (!finalised) MPI_Finalize();
}

void MpiTransport::sendToRoot(const std::string& bytes) {
  if (bytes.size() > static_cast<std::size_t>(INT_MAX))
    throw std::runtime_error("rank " + std::to_string(rank_) + ": results too large to send");
  MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, 0, kRunsTag, MPI_COMM_WORLD);
}

std::string MpiTransport::receiveFrom(int rank) {
  MPI_Status status;
  MPI_Probe(rank, kRunsTag, MPI_COMM_WORLD, &status);
  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  std::string bytes(static_cast<std::size_t>(count), '\0');
  MPI_Recv(bytes.data(), count, MPI_BYTE, rank, kRunsTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return bytes;
}

std::string MpiTransport::broadcastFromRoot(const std::string& bytes) {
  unsigned long long size = bytes.size();
  MPI_Bcast(&size, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
  if (size > static_cast<unsigned long long>(INT_MAX))
    throw std::runtime_error("rank 0: broadcast too large");
  std::string out = rank_ == 0 ? bytes : std::string(static_cast<std::size_t>(size), '\0');
  MPI_Bcast(out.data(), static_cast<int>(size), MPI_BYTE, 0, MPI_COMM_WORLD);
  return out;
}

void MpiTransport::abort(int code) {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code);  // MPI_Abort does not return; in case it does
}

}  // namespace crawler::experiment
