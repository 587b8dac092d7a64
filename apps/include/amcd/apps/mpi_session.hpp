#pragma once
/// MPI for `amcd sweep`: started only when an MPI launcher (mpirun, mpiexec, srun with PMI)
/// started the process, or when asked, so a sweep on one machine pays nothing for it.

#include <string>

namespace amcd::apps {

/// --mpi: auto (MPI when launched by an MPI launcher), on (always), off (never: one rank).
enum class MpiMode { kAuto, kOn, kOff };

/// The MpiMode of "auto", "on" or "off"; InputError naming `option` otherwise.
MpiMode mpi_mode(const std::string& text, const char* option);

/// True when the environment holds an MPI launcher's rank variables (Open MPI's
/// OMPI_COMM_WORLD_SIZE, PMIx's PMIX_RANK, the PMI of MPICH/Hydra, Intel MPI and Slurm's
/// PMI_RANK or PMI_SIZE, MVAPICH's MV2_COMM_WORLD_SIZE).
bool launched_by_mpi_launcher();

/// This process's place among the ranks, MPI_Init at construction when started, MPI_Finalize
/// at destruction. Not copyable.
class MpiSession {
 public:
  /// Starts MPI per `mode` (kOn in a build without MPI: InputError naming --mpi).
  explicit MpiSession(MpiMode mode);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  bool started() const { return started_; }  ///< MPI_Init was called
  int rank() const { return rank_; }         ///< 0 when not started
  int size() const { return size_; }         ///< 1 when not started
  /// For the progress line: "" when started, else why there is one rank.
  const char* note() const;

 private:
  bool started_ = false;
  int rank_ = 0, size_ = 1;
  MpiMode mode_;
};

}  // namespace amcd::apps
