#include "host/cli/mpi_world.h"

#include <cstdlib>

#include "host/common/error.h"

#ifdef SIGCL_HAVE_MPI
#include <mpi.h>
#endif

namespace sigcl::cli {
// Set by OpenMPI's mpirun, PMIx launchers and Slurm's srun; a plain start sets none of them,
// and then MPI is not initialised at all (a singleton MPI_Init can take seconds).
bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}

#ifdef SIGCL_HAVE_MPI

bool mpi_built() { return true; }

MpiWorld::MpiWorld() {
  if (!launched_by_mpi()) return;
  int provided = 0;
  // The devices' host threads never call MPI: only the main thread does.
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  active_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiWorld::~MpiWorld() {
  if (active_) MPI_Finalize();
}

std::vector<std::string> MpiWorld::gather_to_root(const std::string& bytes) const {
  if (!active_) return {bytes};
  const int n = static_cast<int>(bytes.size());
  std::vector<int> sizes(rank_ == 0 ? size_ : 0), offsets(sizes.size());
  MPI_Gather(&n, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::string all;
  if (rank_ == 0) {
    long long total = 0;
    for (int r = 0; r < size_; ++r) offsets[r] = static_cast<int>(total), total += sizes[r];
    if (total > 0x7fffffffLL) throw RuntimeError("MPI gather: the rank reports exceed 2 GiB");
    all.resize(static_cast<std::size_t>(total));
  }
  MPI_Gatherv(bytes.data(), n, MPI_CHAR, all.data(), sizes.data(), offsets.data(), MPI_CHAR, 0,
              MPI_COMM_WORLD);
  std::vector<std::string> out;
  for (int r = 0; rank_ == 0 && r < size_; ++r) out.push_back(all.substr(offsets[r], sizes[r]));
  return out;
}

#else

bool mpi_built() { return false; }

MpiWorld::MpiWorld() {
  // Started by mpirun but built without MPI: every rank would redo the whole manifest.
  if (launched_by_mpi() && std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr &&
      std::string(std::getenv("OMPI_COMM_WORLD_SIZE")) != "1")
    throw InputError(
        "sigcl was built without MPI (no SIGCL_HAVE_MPI): under mpirun every rank "
        "would run the whole manifest; use --shard K/N or rebuild with MPI");
}

MpiWorld::~MpiWorld() = default;

std::vector<std::string> MpiWorld::gather_to_root(const std::string& bytes) const {
  return {bytes};
}

#endif

}  // namespace sigcl::cli
