// SPDX-License-Identifier: GPL-3.0-or-later
// MPI start-up and shut-down that works under mpirun and without it (a
// singleton run: one rank). The `rubble` executable holds one MpiSession for
// its lifetime; library code asks rank() and size().
#pragma once

namespace rubble::mpi {

class Session {
 public:
  /// Initialises MPI (thread level "funneled": only the main thread calls MPI)
  /// when an MPI launcher started the process and MPI is not initialised
  /// yet; a process started without one is a single rank without MPI. Tells
  /// the logger this process's rank.
  Session(int& argc, char**& argv);
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  /// Finalises MPI if this session initialised it.
  ~Session();

 private:
  bool owns_ = false;
};

/// This process's rank in MPI_COMM_WORLD (0 without an MPI session).
int rank();
/// Number of ranks (1 without an MPI session).
int size();
/// True when MPI has been initialised and not finalised.
bool active();
/// Waits for every rank (nothing without an MPI session).
void barrier();
/// Ends every rank of the job with this exit code (MPI_Abort); returns only
/// without an MPI session.
void abort(int code);

}  // namespace rubble::mpi
