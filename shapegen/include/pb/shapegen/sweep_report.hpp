#pragma once
/// The quality of a `shape --sweep` over N, as a table and a plot beside the clump file.
#include <filesystem>
#include <vector>

#include "pb/shapegen/clump_builder.hpp"

namespace pb::shapegen {

/// <stem>_sweep.csv (N, IoU, volume ratio, centroid offset, surface distances, inertia error,
/// seconds, with units) and <stem>_sweep.png (IoU, volume ratio and inertia error vs N),
/// where <stem> is `clump_json` without its extension. Both atomically.
void write_sweep_report(const std::filesystem::path& clump_json, const std::vector<Clump>& clumps);

}  // namespace pb::shapegen
