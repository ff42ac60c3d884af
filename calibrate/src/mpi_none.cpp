// The default, MPI-free build: every evaluation on this process.
#include "pb/calibrate/mpi_farm.hpp"

namespace pb::calibrate {

bool mpi_built() { return false; }

int run_with_mpi(int&, char**&, const Evaluator& local, const std::function<int(const Evaluator&, int)>& drive) {
  return drive(local, 1);
}

}  // namespace pb::calibrate
