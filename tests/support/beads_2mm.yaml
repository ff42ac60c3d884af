# 2 mm glass beads and a Perspex box: the materials of the small lab and calibration tests
# (tests/support/bead_configs.hpp reads this file; the calibrate shell tests start from it).
materials:
  glass: {density: 2500, shear_modulus: 1.0e7, poisson: 0.25}
  perspex: {density: 1190, shear_modulus: 1.0e8, poisson: 0.25}
interactions:
  - {pair: [glass, glass], restitution: 0.5, friction: 0.5, rolling_friction: 0.1}
  - {pair: [glass, perspex], restitution: 0.5, friction: 0.3, rolling_friction: 0.1}
shapes:
  bead: {sphere: 1.0e-3}
