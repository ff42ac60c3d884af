# A GranuDrum-style rotating drum, scaled down: 50 mm across, 10 mm long, half full of
# 1 mm glass beads (about 11,000) behind Perspex end walls that turn with it, at 20 rpm:
# the dynamic angle of repose of the free surface over two turns after a half-turn warm-up.
# For a quick look: --set drum.revolutions=1 --set drum.warmup_revolutions=0.5.
include: glass_beads.yaml
seed: 1
time_step: {rayleigh_fraction: 0.2}
drum:
  drum: {diameter: 0.05, length: 0.01, material: perspex, end_walls: turn}
  feed: [{shape: bead, material: glass, count: 1000}]   # scaled by `fill`
  fill: 0.5
  rpm: 20
  revolutions: 2.5
  warmup_revolutions: 0.5
  samples_per_revolution: 24
  settle: {speed: 0.01, time: 0.05}
