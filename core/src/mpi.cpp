// SPDX-License-Identifier: GPL-3.0-or-later
#include "rubble/core/mpi.hpp"

#include <cstdlib>

#include <mpi.h>

#include "rubble/core/error.hpp"
#include "rubble/core/log.hpp"

namespace rubble::mpi {

bool active() {
  int init = 0, fin = 0;
  MPI_Initialized(&init);
  MPI_Finalized(&fin);
  return init && !fin;
}

int rank() {
  if (!active()) return 0;
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

int size() {
  if (!active()) return 1;
  int s = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &s);
  return s;
}

void abort(int code) {
  if (active()) MPI_Abort(MPI_COMM_WORLD, code);
}

void barrier() {
  if (active()) MPI_Barrier(MPI_COMM_WORLD);
}

namespace {
// Whether an MPI launcher started this process (mpirun/mpiexec of Open MPI
// or MPICH, srun with PMI or PMIx): only then is there more than one rank.
bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}
}  // namespace

Session::Session(int& argc, char**& argv) {
  int init = 0;
  MPI_Initialized(&init);
  // A process started without a launcher is one rank and needs no MPI: not
  // initialising it there also avoids Open MPI's singleton start-up, whose
  // session directory under /tmp is shared by every singleton on the
  // machine, and which failed ("orte_session_dir failed") when another
  // process removed that directory as it exited (seen in a CI run).
  if (!init && launched_by_mpi()) {
    int provided = 0;
    if (MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
      throw RunError("MPI could not be initialised (is Open MPI installed? apt-get install openmpi-bin)");
    owns_ = true;
  }
  log::set_rank(rank(), size());
}

Session::~Session() {
  if (owns_ && active()) MPI_Finalize();
}

}  // namespace rubble::mpi
