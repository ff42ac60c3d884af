#pragma once
/// Counts the bodies that pass below an outlet height (a funnel's stem exit), each once, with
/// the time, material and mass of each passage.
#include <nlohmann/json.hpp>
#include <unordered_set>
#include <vector>

#include "pb/dem/simulation.hpp"

namespace pb::lab {

struct Passage {
  double t;
  int material;
  double mass;
};

class OutletCounter {
 public:
  explicit OutletCounter(double outlet_z = 0) : z_(outlet_z) {}
  /// Records the bodies of `sim` below the outlet for the first time; returns how many are
  /// still above it.
  long update(const dem::Simulation& sim);
  const std::vector<Passage>& passages() const { return passages_; }
  double mass_out() const { return mass_; }
  double last_out() const { return passages_.empty() ? 0.0 : passages_.back().t; }
  /// State for a checkpoint, and back.
  nlohmann::json to_json() const;
  void from_json(const nlohmann::json& j);

 private:
  double z_;
  std::unordered_set<long> out_;
  std::vector<Passage> passages_;
  double mass_ = 0;
};

}  // namespace pb::lab
