# Binary BP/TAED mixture, clumped-sphere model (thesis Ch. 3–4). SI units.
# Use from a lab config with `include: ../study/binary_bp_taed_clumps.yaml`.
# Shapes: the study's XRT scans are not public; shapes/taed_5.json and shapes/bp_8.json are
# shapegen clumps of synthetic grains scaled to the study's volume-equivalent diameters
# (`powderbench grain bumpy --dv-mm 0.938`, `grain agglomerate --dv-mm 1.058`, then
# `shape --spheres 5|8`). Replace them with clumps of your own scans.
materials:
  BP:      {density: 1000, shear_modulus: 1.0e7, poisson: 0.25}   # Table 4.1
  TAED:    {density: 1000, shear_modulus: 1.0e7, poisson: 0.25}   # Table 4.1
  perspex: {density: 1190, shear_modulus: 1.0e8, poisson: 0.25}   # Table 4.1 (wall)
interactions:
  # restitution (CoR) and friction (CoF): Table 4.1; rolling friction 0.01 for clumps: Table 4.1 (CRF clumped spheres)
  - {pair: [BP, BP],        restitution: 0.20, friction: 0.62, rolling_friction: 0.01}
  - {pair: [BP, TAED],      restitution: 0.30, friction: 0.69, rolling_friction: 0.01}
  - {pair: [BP, perspex],   restitution: 0.28, friction: 0.42, rolling_friction: 0.01}
  - {pair: [TAED, TAED],    restitution: 0.32, friction: 0.76, rolling_friction: 0.01}
  - {pair: [TAED, perspex], restitution: 0.32, friction: 0.36, rolling_friction: 0.01}
shapes:
  TAED: {clump: shapes/taed_5.json}   # 5-sphere, d_v 938 µm (Tables 3.1 / 4.2)
  BP:   {clump: shapes/bp_8.json}     # 8-sphere, d_v 1058 µm (Tables 3.1 / 4.2)
# Tables 3.1 / 4.2: 57,902 TAED (25 g) and 52,098 BP (32 g); angle of repose TAED 36.0°,
# BP 33.0° (experiment), 36.2° / 33.0° (the study's simulation).
