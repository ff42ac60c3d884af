# Radial segregation by size in a turning drum: 1 mm and 2 mm glass-like beads, equal volumes,
# 40 mm across, 8 mm long, 40 % full, 30 rpm, two turns (2,592 beads; ~6 min on one thread).
# The fine beads' radial index falls below 1 (to the core of the circulation), the coarse
# beads' rises above it (docs/validation.md).
materials:
  small: {density: 2500, shear_modulus: 1.0e7, poisson: 0.25}
  large: {density: 2500, shear_modulus: 1.0e7, poisson: 0.25}
  perspex: {density: 1190, shear_modulus: 1.0e8, poisson: 0.25}
interactions:
  - {pair: [small, small], restitution: 0.5, friction: 0.5, rolling_friction: 0.05}
  - {pair: [large, large], restitution: 0.5, friction: 0.5, rolling_friction: 0.05}
  - {pair: [small, large], restitution: 0.5, friction: 0.5, rolling_friction: 0.05}
  - {pair: [small, perspex], restitution: 0.5, friction: 0.3, rolling_friction: 0.05}
  - {pair: [large, perspex], restitution: 0.5, friction: 0.3, rolling_friction: 0.05}
shapes:
  fine: {sphere: 0.5e-3}
  coarse: {sphere: 1.0e-3}
seed: 2
time_step: {rayleigh_fraction: 0.2}
drum:
  drum: {diameter: 0.04, length: 0.008, material: perspex}
  feed: [{shape: fine, material: small, count: 800}, {shape: coarse, material: large, count: 100}]
  fill: 0.4
  rpm: 30
  revolutions: 2
  warmup_revolutions: 0.5
  samples_per_revolution: 12
  settle: {speed: 0.02, time: 0.03}
