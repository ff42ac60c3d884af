#pragma once
// Config text shared by the lab and calibration tests: 2 mm glass beads and a Perspex box
// (tests/support/beads_2mm.yaml, which the calibrate shell tests use too).
#include <string>

#include "support/temp_dir.hpp"

namespace pb::test {

inline const std::string kBeads2mm = read_text(std::string(PB_SOURCE_DIR) + "/tests/support/beads_2mm.yaml");

}  // namespace pb::test
