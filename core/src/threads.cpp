#include "pb/core/threads.hpp"

#include <omp.h>
#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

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

std::optional<double> core_round_trip_ns() {
  cpu_set_t allowed;
  if (sched_getaffinity(0, sizeof(allowed), &allowed) != 0) return std::nullopt;
  int core[2], found = 0;
  for (int c = 0; c < CPU_SETSIZE && found < 2; ++c)
    if (CPU_ISSET(c, &allowed)) core[found++] = c;
  if (found < 2) return std::nullopt;
  constexpr long kBlock = 1000, kBlocks = 21;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(100);
  struct alignas(64) Line {
    std::atomic<long> value{0};
  } line;
  std::atomic<bool> stop{false};
  auto pin = [](int c) {
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(c, &one);
    pthread_setaffinity_np(pthread_self(), sizeof(one), &one);
  };
  // Waits until the line holds `want`; false once `stop` is set (checked every 1024 loads).
  auto await = [&](long want, bool keep_time) {
    for (long spin = 1;; ++spin) {
      if (line.value.load(std::memory_order_acquire) == want) return true;
      if ((spin & 1023) == 0) {
        if (keep_time && std::chrono::steady_clock::now() > deadline) stop.store(true);
        if (stop.load(std::memory_order_relaxed)) return false;
      }
    }
  };
  std::vector<double> blocks;  // ns per round trip
  std::thread answer([&] {     // answers each odd value with the next even one
    pin(core[1]);
    for (long v = 1; await(v, false); v += 2) line.value.store(v + 1, std::memory_order_release);
  });
  std::thread ask([&] {
    pin(core[0]);
    long v = 1;
    for (long b = 0; b < kBlocks && !stop.load(); ++b) {
      const auto t0 = std::chrono::steady_clock::now();
      long k = 0;
      for (; k < kBlock; ++k, v += 2) {
        line.value.store(v, std::memory_order_release);
        if (!await(v + 1, true)) break;
      }
      if (k < kBlock) break;
      blocks.push_back(std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / kBlock);
    }
    stop.store(true);
  });
  ask.join();
  answer.join();
  if (blocks.empty()) return std::nullopt;
  std::nth_element(blocks.begin(), blocks.begin() + blocks.size() / 2, blocks.end());
  return blocks[blocks.size() / 2];
}

void use_available_cores() {
  if (std::getenv("OMP_NUM_THREADS")) return;
  omp_set_num_threads(available_cores());
}

}  // namespace pb
