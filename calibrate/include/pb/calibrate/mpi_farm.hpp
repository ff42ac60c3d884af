#pragma once
/// Calibration beyond one machine: under `mpirun -np K powderbench calibrate …` (a build with
/// -DPB_WITH_MPI=ON) rank 0 drives the optimiser and writes the history, and ranks 1 … K−1
/// evaluate points. Without MPI, or with one rank, nothing changes.
#include <functional>
#include <optional>

#include "pb/calibrate/calibration.hpp"

namespace pb::calibrate {

/// True in a build with MPI.
bool mpi_built();

/// Runs `drive` on rank 0 with an evaluator that sends each point to a free worker rank
/// (several points at once when the caller evaluates concurrently: pass jobs = workers),
/// while the other ranks serve points with `local` until rank 0 is done. Returns drive()'s
/// value on rank 0 and 0 on the workers. Without MPI or with one rank: drive(local, 1).
int run_with_mpi(int& argc, char**& argv, const Evaluator& local,
                 const std::function<int(const Evaluator& evaluate, int workers)>& drive);

}  // namespace pb::calibrate
