# Vertical vibration (6 mm, 8 Hz — the study's §4.3 settings) of the glass-bead heap made by
# heap_glass_beads.yaml; snapshots for CoV vs time with `image bins3d` or `render` + `image analyse`.
#   powderbench heap data/lab/heap_glass_beads.yaml -o glass_heap
#   powderbench vibrate data/lab/vibrate_glass_beads.yaml -o glass_vibrate
include: glass_beads.yaml
time_step: {rayleigh_fraction: 0.2}
vibrate:
  from: ../../glass_heap/particles_final.csv
  box: {width: 0.060, depth: 0.008, height: 0.050, material: perspex}
  amplitude: 0.006
  frequency: 8
  duration: 0.5
  snapshots: [0.125, 0.25, 0.5]
