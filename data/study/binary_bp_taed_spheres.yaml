# Binary BP/TAED mixture, spheres with calibrated rolling friction (thesis §3.3.3, Ch. 4). SI units.
materials:
  BP:      {density: 1000, shear_modulus: 1.0e7, poisson: 0.25}   # Table 4.1
  TAED:    {density: 1000, shear_modulus: 1.0e7, poisson: 0.25}   # Table 4.1
  perspex: {density: 1190, shear_modulus: 1.0e8, poisson: 0.25}   # Table 4.1 (wall)
interactions:
  # CoR, CoF: Table 4.1; rolling friction for spheres: Table 3.2 (= Table 4.1 CRF spheres)
  - {pair: [BP, BP],        restitution: 0.20, friction: 0.62, rolling_friction: 0.064}
  - {pair: [BP, TAED],      restitution: 0.30, friction: 0.69, rolling_friction: 0.073}
  - {pair: [BP, perspex],   restitution: 0.28, friction: 0.42, rolling_friction: 0.064}
  - {pair: [TAED, TAED],    restitution: 0.32, friction: 0.76, rolling_friction: 0.082}
  - {pair: [TAED, perspex], restitution: 0.32, friction: 0.36, rolling_friction: 0.082}
shapes:
  TAED: {sphere: 0.469e-3}   # d_v 938 µm (Table 4.2)
  BP:   {sphere: 0.529e-3}   # d_v 1058 µm (Table 4.2)
