# The thesis' numbers that `powderbench study` sets beside ours (shared/reference, Ch. 4–6).
# Each entry: value and where it is in the thesis. CoV values of the front view are from the
# experiment's image analysis unless the reference says DEM.
ch4:
  front_view_cov_before_BP:   {value: 0.27, ref: "§4.4, Fig. 4.13: front view before vibration (experiment)"}
  front_view_cov_before_TAED: {value: 0.33, ref: "§4.4, Fig. 4.13: front view before vibration (experiment)"}
  front_view_cov_after_BP:    {value: 0.25, ref: "§4.4, Fig. 4.13: after 10 s of 6 mm / 8 Hz vibration"}
  front_view_cov_after_TAED:  {value: 0.20, ref: "§4.4, Fig. 4.13: after 10 s of 6 mm / 8 Hz vibration"}
  middle_layer_cov:           {value: 0.11, ref: "§4.4, Fig. 4.13: middle layer (DEM), both materials"}
  cov_r_front_layer_clumps:   {value: 0.14, ref: "§4.3: CoV_r, clumped spheres, front layer"}
  cov_r_front_layer_rolling:  {value: 0.15, ref: "§4.3: CoV_r, rolling friction, front layer"}
  cov_r_front_view_clumps:    {value: 0.19, ref: "§4.3: CoV_r, clumped spheres, front view"}
  angle_TAED_deg:             {value: 36.2, ref: "Tables 3.1/4.2: TAED angle of repose (DEM; experiment 36.0)"}
  angle_BP_deg:               {value: 33.0, ref: "Tables 3.1/4.2: BP angle of repose (DEM and experiment)"}
ch5:
  ep_cov_reduction_by_coating: {value: 0.40, ref: "§5.8.1, Fig. 5.10: coating cuts EP's front-view CoV by at least 40 %"}
  cov_r_whole_EP:              {value: 0.21, ref: "§5.8.2: CoV_r of EP, whole mixture"}
  cov_r_front_layer_EP:        {value: 0.50, ref: "§5.8.2: CoV_r of EP, front layer"}
  sticky_s_n_EP:               {value: 2.58, ref: "§5.9, Fig. 5.20: all surface energies 0.25 J/m², S_n of EP"}
  sticky_cov_EP:               {value: 0.98, ref: "§5.9, Fig. 5.20: all surface energies 0.25 J/m², CoV of EP"}
  angle_BP_deg:                {value: 40.0, ref: "Table 5.1: BP angle of repose (uncoated system)"}
  angle_uncoated_deg:          {value: 36.0, ref: "§5.8.1, Fig. 5.14: ternary heap angle, uncoated EP (DEM; experiment 36.4)"}
  angle_coated_deg:            {value: 37.6, ref: "§5.8.1, Fig. 5.14: ternary heap angle, coated EP (DEM; experiment 38.0)"}
  taed_cov_uncoated:           {value: 0.76, ref: "§5.8.1, Fig. 5.14: TAED front-view CoV before coating the EP"}
  taed_cov_coated:             {value: 0.74, ref: "§5.8.1, Fig. 5.14: TAED front-view CoV after coating the EP"}
  discharge_uncoated_s:        {value: 2.22, ref: "§5.8.1: time to empty the funnel, uncoated EP (experiment)"}
  discharge_coated_s:          {value: 2.32, ref: "§5.8.1: time to empty the funnel, coated EP (experiment)"}
ch6:
  angle_group1_deg:   {value: 31.2, ref: "Table 6.1: TAED, scaling group 1 (diameter ×1)"}
  angle_group4_deg:   {value: 32.8, ref: "Table 6.1: TAED, scaling group 4 (diameter ×2)"}
  density_group1:     {value: 443, ref: "Table 6.1: TAED packing density [kg/m³], group 1"}
  density_group4:     {value: 428, ref: "Table 6.1: TAED packing density [kg/m³], group 4"}
  particles_group4:   {value: 6025, ref: "Table 6.1: TAED particles in the heap, group 4"}
  ep_cov_reduction_agglomerated: {value: 0.40, ref: "§6.6, Conclusions: agglomerated EP cuts EP's CoV by 40 % (Fig. 6.9–6.12: 40–50 %)"}
