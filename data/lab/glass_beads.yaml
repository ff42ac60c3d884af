# Monodisperse glass beads, d = 1 mm, for the heap/pack comparison with LIGGGHTS 3.8
# (data/bench/liggghts_heap_glass.in). Stiffness reduced (G = 10 MPa) for speed, as in the study.
materials:
  glass:   {density: 2500, shear_modulus: 1.0e7, poisson: 0.25}
  perspex: {density: 1190, shear_modulus: 1.0e8, poisson: 0.25}
interactions:
  - {pair: [glass, glass],   restitution: 0.5, friction: 0.5, rolling_friction: 0.1}
  - {pair: [glass, perspex], restitution: 0.5, friction: 0.3, rolling_friction: 0.1}
shapes:
  bead: {sphere: 0.5e-3}
