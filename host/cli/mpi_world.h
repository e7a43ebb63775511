#pragma once
// The MPI job this process belongs to, if any. Built without MPI (no SIGCL_HAVE_MPI), or started
// outside mpirun/srun, it is a world of one and nothing is initialised. Under a launcher, the
// ranks only ever meet in gather_to_root(): each rank's report, as bytes, to rank 0.
#include <string>
#include <vector>

namespace sigcl::cli {

class MpiWorld {
 public:
  MpiWorld();   // MPI_Init when launched by an MPI launcher
  ~MpiWorld();  // MPI_Finalize
  MpiWorld(const MpiWorld&) = delete;
  MpiWorld& operator=(const MpiWorld&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool active() const { return active_; }

  // Every rank's `bytes` on rank 0 (in rank order); an empty vector on the other ranks.
  std::vector<std::string> gather_to_root(const std::string& bytes) const;

 private:
  int rank_ = 0, size_ = 1;
  bool active_ = false;
};

// Whether an MPI launcher (mpirun, srun, a PMIx server) started this process.
bool launched_by_mpi();

// Whether this binary was built with MPI.
bool mpi_built();

}  // namespace sigcl::cli
