#include "amcd/apps/mpi_session.hpp"

#include <cstdlib>

#include "amcd/model/errors.hpp"

#ifdef AMCD_HAVE_MPI
#include <mpi.h>
#endif

namespace amcd::apps {

MpiMode mpi_mode(const std::string& text, const char* option) {
  if (text == "auto") return MpiMode::kAuto;
  if (text == "on") return MpiMode::kOn;
  if (text == "off") return MpiMode::kOff;
  throw InputError(std::string(option) + ": '" + text + "' is not auto, on or off");
}

bool launched_by_mpi_launcher() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE", "MV2_COMM_WORLD_SIZE"})
    if (const char* value = std::getenv(name); value && *value) return true;
  return false;
}

MpiSession::MpiSession(MpiMode mode) : mode_(mode) {
  const bool start = mode == MpiMode::kOn || (mode == MpiMode::kAuto && launched_by_mpi_launcher());
  if (!start) return;
#ifdef AMCD_HAVE_MPI
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);  // MPI from the main thread only
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  started_ = true;
#else
  if (mode == MpiMode::kOn) throw InputError("--mpi on: this amcd was built without MPI (threads only)");
#endif
}

MpiSession::~MpiSession() {
#ifdef AMCD_HAVE_MPI
  if (started_) MPI_Finalize();
#endif
}

const char* MpiSession::note() const {
  if (started_) return "";
#ifdef AMCD_HAVE_MPI
  if (mode_ == MpiMode::kOff) return " (--mpi off)";
  return " (no MPI launcher: MPI not started)";
#else
  return " (built without MPI: threads only)";
#endif
}

}  // namespace amcd::apps
