#pragma once
// Calibration options for the tests: the progress line off. A function rather than
// `{.progress = false}`, which leaves the members before `progress` unnamed (GCC warns).
#include "pb/calibrate/calibration.hpp"

namespace pb::test {

inline calibrate::CalibrationOptions quiet() {
  calibrate::CalibrationOptions o;
  o.progress = false;
  return o;
}

}  // namespace pb::test
