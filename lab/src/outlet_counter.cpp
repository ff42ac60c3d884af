#include "pb/lab/outlet_counter.hpp"

#include <algorithm>

namespace pb::lab {

long OutletCounter::update(const dem::Simulation& sim) {
  const auto& b = sim.bodies();
  long above = 0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (b.x[i].z() >= z_) {
      ++above;
    } else if (out_.insert(b.id[i]).second) {
      passages_.push_back({sim.time(), b.material[i], b.mass[i]});
      mass_ += b.mass[i];
    }
  }
  return above;
}

nlohmann::json OutletCounter::to_json() const {
  std::vector<long> ids(out_.begin(), out_.end());
  std::sort(ids.begin(), ids.end());
  nlohmann::json p = nlohmann::json::array();
  for (const auto& e : passages_) p.push_back({e.t, e.material, e.mass});
  return {{"out_ids", ids}, {"passages", p}};
}

void OutletCounter::from_json(const nlohmann::json& j) {
  out_.clear();
  passages_.clear();
  mass_ = 0;
  for (long id : j.at("out_ids")) out_.insert(id);
  for (const auto& p : j.at("passages")) {
    passages_.push_back({p[0].get<double>(), p[1].get<int>(), p[2].get<double>()});
    mass_ += passages_.back().mass;
  }
}

}  // namespace pb::lab
