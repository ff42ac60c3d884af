# A TAED clump dropped from the box height (200 mm) onto Perspex (thesis §3.2: restitution by
# drop tests). The measured value differs from the input pair CoR for a clump: rotation
# takes energy, and the first contact is off-centre.
include: ../study/binary_bp_taed_clumps.yaml
time_step: {rayleigh_fraction: 0.1}
drop: {shape: TAED, material: TAED, plate_material: perspex, height: 0.2}
