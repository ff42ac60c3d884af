#pragma once
/// How many threads a run may use on this machine, and OpenMP waits that give a shared core
/// back instead of spinning on it.
#include <optional>

namespace pb {

/// Cores this process may run on: its affinity mask, capped by a cgroup CPU quota
/// (v2 cpu.max or v1 cpu.cfs_quota_us / cpu.cfs_period_us), rounded up; at least 1.
int available_cores();

/// The CPU quota of this process' cgroup in cores (quota / period), if it has one.
std::optional<double> cgroup_cpu_quota();

/// Call first in main(). libgomp reads its wait policy once, before main, so when neither
/// OMP_WAIT_POLICY nor GOMP_SPINCOUNT is set this re-executes the program with a short spin
/// (GOMP_SPINCOUNT = kShortSpin, then a futex sleep): a thread waiting at a barrier for a
/// preempted partner then gives its core back rather than spinning for ~1 ms on it. Returns
/// only when no re-exec happened (or it failed).
void use_short_openmp_spins(char** argv);

/// The round trip of a cache line between the first two cores this process may use [ns]:
/// two threads pinned to them pass a counter back and forth, the median of blocks of
/// passes. Two threads' gain on a DEM step falls as it grows (the records at their shares'
/// boundary cross between the cores every step). Nothing with fewer than two cores, or when
/// no block completes within 0.1 s (a partner core held by another process).
std::optional<double> core_round_trip_ns();

/// Default OpenMP team size: available_cores() unless OMP_NUM_THREADS is set.
void use_available_cores();

/// Iterations a waiting OpenMP thread spins before it sleeps (libgomp's default is 300,000).
inline constexpr int kShortSpin = 2000;

}  // namespace pb
