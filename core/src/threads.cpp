#include "pb/core/threads.hpp"

#include <omp.h>
#include <sched.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>

namespace pb {
namespace {

/// The cgroup path of this process for `controller` (v1), or of the unified hierarchy (v2).
std::string cgroup_dir(const std::string& controller) {
  std::ifstream in("/proc/self/cgroup");
  std::string line, unified;
  while (std::getline(in, line)) {
    const auto a = line.find(':'), b = line.find(':', a + 1);
    if (a == std::string::npos || b == std::string::npos) continue;
    const std::string controllers = line.substr(a + 1, b - a - 1), path = line.substr(b + 1);
    if (controllers.empty()) unified = "/sys/fs/cgroup" + path;
    for (std::size_t s = 0; s <= controllers.size();) {
      const auto e = std::min(controllers.find(',', s), controllers.size());
      if (controllers.substr(s, e - s) == controller) return "/sys/fs/cgroup/" + controllers + path;
      s = e + 1;
    }
  }
  return unified;
}

}  // namespace

std::optional<double> cgroup_cpu_quota() {
  // v2: "max 100000" or "200000 100000" in cpu.max
  if (const std::string dir = cgroup_dir(""); !dir.empty()) {
    std::ifstream in(dir + "/cpu.max");
    std::string quota;
    double period = 0;
    if (in >> quota >> period && quota != "max" && period > 0) {
      const double q = std::strtod(quota.c_str(), nullptr);
      if (q > 0) return q / period;
    }
  }
  // v1: cpu.cfs_quota_us (-1: none) over cpu.cfs_period_us
  for (const std::string& dir : {cgroup_dir("cpu"), std::string("/sys/fs/cgroup/cpu")}) {
    std::ifstream q(dir + "/cpu.cfs_quota_us"), p(dir + "/cpu.cfs_period_us");
    double quota = -1, period = 0;
    if (q >> quota && p >> period && quota > 0 && period > 0) return quota / period;
  }
  return std::nullopt;
}

int available_cores() {
  int cores = 0;
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof(set), &set) == 0) cores = CPU_COUNT(&set);
  if (cores <= 0) cores = static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN));
  if (const auto quota = cgroup_cpu_quota()) cores = std::min(cores, static_cast<int>(std::ceil(*quota - 1e-9)));
  return std::max(1, cores);
}

void use_short_openmp_spins(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") || std::getenv("GOMP_SPINCOUNT")) return;
  setenv("GOMP_SPINCOUNT", std::to_string(kShortSpin).c_str(), 1);
  execv("/proc/self/exe", argv);  // returns only on failure: run on with libgomp's defaults
}

void use_available_cores() {
  if (std::getenv("OMP_NUM_THREADS")) return;
  omp_set_num_threads(available_cores());
}

}  // namespace pb
