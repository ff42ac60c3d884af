# Ternary BP/TAED/EP mixture with coated (cohesive) enzyme-placebo granules (thesis Ch. 5). SI units.
# Table 5.1: sizes BP 425–500, TAED 850–1000, EP 600–700 µm; 633,597 / 4,667 / 1,401 particles;
# 28.53 / 1.71 / 0.61 g; mass generation rates 18.5 / 1.1 / 0.4 g/s (feed: in the lab config);
# 92 / 6 / 2 wt %; angle of repose (uncoated) 40.0 / 36.0 / 31.0°.
# Shapes: 5-sphere BP and TAED, 1-sphere EP in the study; here spheres of the sieve-cut mid
# sizes with the rolling friction of Table 5.1 (replace with clumps of your scans).
materials:
  BP:      {density: 780,  shear_modulus: 1.0e8, poisson: 0.25}   # Table 5.1
  TAED:    {density: 850,  shear_modulus: 1.0e8, poisson: 0.25}   # Table 5.1
  EP:      {density: 2320, shear_modulus: 1.0e8, poisson: 0.25}   # Table 5.1
  perspex: {density: 1180, shear_modulus: 1.0e9, poisson: 0.25}   # Table 5.1 (wall)
interactions:
  # CoF and CoR: Table 5.1; rolling friction per material (Table 5.1: BP 0.10, TAED 0.01,
  # EP 0.05, Perspex 0.01) — a pair takes the larger of its two materials' values.
  # Surface energy: EP–EP 0.25 J/m² at 2.5 wt % PEG (Fig. 5.6, §5.5); EP–BP 0.037 and
  # EP–TAED 0.060 J/m² (§5.5, eq. 5.1); uncoated EP: set all three to 0.
  - {pair: [BP, BP],        restitution: 0.20, friction: 0.62, rolling_friction: 0.10}
  - {pair: [BP, TAED],      restitution: 0.30, friction: 0.69, rolling_friction: 0.10}
  - {pair: [BP, EP],        restitution: 0.20, friction: 0.70, rolling_friction: 0.10, surface_energy: 0.037}
  - {pair: [BP, perspex],   restitution: 0.28, friction: 0.42, rolling_friction: 0.10}
  - {pair: [TAED, TAED],    restitution: 0.32, friction: 0.75, rolling_friction: 0.01}
  - {pair: [TAED, EP],      restitution: 0.20, friction: 0.75, rolling_friction: 0.05, surface_energy: 0.060}
  - {pair: [TAED, perspex], restitution: 0.32, friction: 0.36, rolling_friction: 0.01}
  - {pair: [EP, EP],        restitution: 0.10, friction: 0.75, rolling_friction: 0.05, surface_energy: 0.25}
  - {pair: [EP, perspex],   restitution: 0.20, friction: 0.75, rolling_friction: 0.05}
shapes:
  BP:   {sphere: 0.23125e-3}   # 425–500 µm mid size (Table 5.1)
  TAED: {sphere: 0.4625e-3}    # 850–1000 µm mid size (Table 5.1)
  EP:   {sphere: 0.325e-3}     # 600–700 µm mid size (Table 5.1)
# EP surface energy range studied: 0–0.35 J/m² (Fig. 5.6).
