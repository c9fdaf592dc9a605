// Transport over MPI (Open MPI, Debian libopenmpi-dev; built when CMake finds MPI): the ranks of
// `mpirun -np K crawler experiment ...` (or `srun` under Slurm) share the experiment's runs.
#pragma once

#include <string>

#include "crawler/experiment/experiment.hpp"

namespace crawler::experiment {

class MpiTransport : public Transport {
 public:
  // True when this process was started by an MPI launcher (mpirun, mpiexec, srun): only then
  // is MPI initialised, so a plain `crawler experiment` never touches MPI.
  static bool launched();
  MpiTransport();            // MPI_Init
  ~MpiTransport() override;  // MPI_Finalize
  MpiTransport(const MpiTransport&) = delete;
  MpiTransport& operator=(const MpiTransport&) = delete;

  int rank() const override { return rank_; }
  int size() const override { return size_; }
  void sendToRoot(const std::string& bytes) override;
  std::string receiveFrom(int rank) override;
  std::string broadcastFromRoot(const std::string& bytes) override;
  // Ends every rank (MPI_Abort) with `code`: a rank that fails must not leave the others
  // waiting for it.
  [[noreturn]] void abort(int code);

 private:
  int rank_ = 0, size_ = 1;
};

}  // namespace crawler::experiment
