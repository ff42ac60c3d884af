# pack_glass_beads.yaml without rolling friction (the physics shared exactly with LIGGGHTS).
# Twin of data/bench/liggghts_pack_glass_mu_r0.in.
include: pack_glass_beads.yaml
interactions:
  - {pair: [glass, glass],   restitution: 0.5, friction: 0.5, rolling_friction: 0.0}
  - {pair: [glass, perspex], restitution: 0.5, friction: 0.3, rolling_friction: 0.0}
pack:
  cylinder: {diameter: 0.016, height: 0.04, material: perspex}
  feed: [{shape: bead, material: glass, count: 3000}]
  pour_height: 0.03
  core_margin: 0.003
  settle: {speed: 0.005, time: 0.05}
  max_time: 2
