// The team size of a step, by measurement (see TeamTuner in engine_state.hpp).
#include <algorithm>

#include "engine_state.hpp"

namespace pb::dem {
namespace {

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

}  // namespace

void TeamTuner::start(int threads) {
  threads_ = current_ = threads;
  candidates_.clear();
  for (int n : {threads, threads - 1, 1})  // all; one core lost to another process; one
    if (n >= 1 && std::find(candidates_.begin(), candidates_.end(), n) == candidates_.end()) candidates_.push_back(n);
  probing_ = -1;
  since_ = 0;
  interval_ = kFirstInterval;
  steady_.clear();
  probe_.clear();
}

int TeamTuner::next_candidate(int from) const {
  for (int k = from; k < static_cast<int>(candidates_.size()); ++k)
    if (candidates_[k] != current_) return k;
  return -1;
}

int TeamTuner::size(int threads) {
  if (threads != threads_) start(threads);
  last_ = fixed > 0 ? std::min(fixed, threads) : probing_ >= 0 ? candidates_[probing_] : current_;
  return last_;
}

void TeamTuner::record(double seconds) {
  if (fixed > 0 || threads_ <= 1) return;
  if (probing_ < 0) {
    if (++since_ > kSkip) steady_.push_back(seconds);
    if (steady_.size() > static_cast<std::size_t>(kWindow)) steady_.erase(steady_.begin());
    if (since_ < interval_ || steady_.size() < static_cast<std::size_t>(kWindow)) return;
    probing_ = next_candidate(0);
    probe_.clear();
    since_ = 0;
    return;
  }
  if (++since_ > kSkip) probe_.push_back(seconds);
  if (probe_.size() < static_cast<std::size_t>(kWindow)) return;
  const double here = median(steady_), there = median(probe_);
  if (there < 0.9 * here) {  // switch, and look again soon
    current_ = candidates_[probing_];
    steady_ = probe_;
    interval_ = kFirstInterval;
    probing_ = -1;
  } else if ((probing_ = next_candidate(probing_ + 1)) < 0) {  // all tried: the current team stays
    interval_ = std::min(2 * interval_, kLongestInterval);
  }
  probe_.clear();
  since_ = 0;
}

}  // namespace pb::dem
