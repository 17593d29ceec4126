# Calibrated profile: the built-in literature defaults (config/ornithopter.yaml) with the
# constants the paper does not print identified against its claims (config/claims.yaml);
# bounds and their sources: docs/parameters.md; results: docs/validation.md.
# Full-grid scorecard: 29 of 43 claims pass, distance to the paper's numbers 1.930
# (literature defaults: 20 of 43).
# Fails: fig13_stall_part_of_cycle, fig15_eta_peak_4hz, fig15_eta_about_03, fig15_fx_rise_then_fall, fig16_best_a1_25_30, fig17_fz_contrasts_fx, fig18_eta_improves_with_v, fig20_best_eta_2deg, table3_eta_042, table3_gain_8_percent, table3_thrust_higher, abstract_gain_15_percent, abstract_sensitivity_ranking, fig23_fz_rises_a2_above_a1
# Search: 400 evaluations, 24 generations, 2152 s.
# Produced by: ornithopter calibrate --threads 2 --max-evals 400 --max-seconds 2700 --out config/paper.yaml --path-csv docs/validation/calibrate_path.csv
/**:
  ros__parameters:
    aero:
      stall_angle_deg: 8.945   # literature 12, bounds [8, 25]
      cl_stall: 1.093   # literature 0.8, bounds [0.5, 1.2]
      cd0: 0.02011   # literature 0.02, bounds [0.008, 0.05]
      cd_stall: 0.07954   # literature 0.05, bounds [0, 0.15]
      cd_max: 1.729   # literature 2, bounds [1.2, 2]
      lift_slope_per_rad: 3.542   # literature 4.5, bounds [3.5, 6.2832]
    wing:
      torsional_inertia_kgm: 0.0004418   # literature 0.0001, bounds [0.00002, 0.0006]
      torsion_damping_ratio: 0.126   # literature 0.05, bounds [0.01, 0.15]
    body:
      drag_area_m2: 0.005956   # literature 0.003, bounds [0.001, 0.006]
