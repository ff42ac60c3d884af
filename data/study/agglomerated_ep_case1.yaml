# Ternary mixture with spherical EP granules, size scale 1.587 (thesis §6.5, Table 6.2, case 1). SI units.
# Table 6.2: 205,774 BP / 1,517 TAED / 554 EP; 37.03 / 2.22 / 0.74 g; 92.59 / 5.56 / 1.85 wt %.
# Sizes: the sieve-cut mid sizes of Table 6.2 × the diameter scale 1.587 (Table 6.3 / §6.4).
materials:
  BP:      {density: 780,  shear_modulus: 1.0e8, poisson: 0.25}   # Table 6.2
  TAED:    {density: 850,  shear_modulus: 1.0e8, poisson: 0.25}   # Table 6.2
  EP:      {density: 2320, shear_modulus: 1.0e8, poisson: 0.25}   # Table 6.2
  perspex: {density: 1180, shear_modulus: 1.0e9, poisson: 0.25}   # Table 6.2 (wall)
interactions:
  # CoF, CoR: Table 6.2; rolling friction per material (BP 0.10, TAED 0.01, EP 0.05,
  # Perspex 0.01), a pair taking the larger value.
  - {pair: [BP, BP],        restitution: 0.20, friction: 0.62, rolling_friction: 0.10}
  - {pair: [BP, TAED],      restitution: 0.30, friction: 0.69, rolling_friction: 0.10}
  - {pair: [BP, EP],        restitution: 0.20, friction: 0.70, rolling_friction: 0.10}
  - {pair: [BP, perspex],   restitution: 0.28, friction: 0.42, rolling_friction: 0.10}
  - {pair: [TAED, TAED],    restitution: 0.32, friction: 0.75, rolling_friction: 0.01}
  - {pair: [TAED, EP],      restitution: 0.20, friction: 0.75, rolling_friction: 0.05}
  - {pair: [TAED, perspex], restitution: 0.32, friction: 0.36, rolling_friction: 0.01}
  - {pair: [EP, EP],        restitution: 0.10, friction: 0.75, rolling_friction: 0.05}
  - {pair: [EP, perspex],   restitution: 0.20, friction: 0.75, rolling_friction: 0.05}
shapes:
  BP:   {sphere: 0.367e-3}   # 462.5 µm × 1.587 / 2
  TAED: {sphere: 0.734e-3}   # 925 µm × 1.587 / 2
  EP:   {sphere: 0.516e-3}   # 650 µm × 1.587 / 2
