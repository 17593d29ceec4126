# Calibrated profile: the built-in literature defaults (config/ornithopter.yaml) with the
# constants the paper does not print identified against its claims (config/claims.yaml);
# bounds and their sources: docs/parameters.md; results: docs/validation.md.
# Full-grid scorecard: 36 of 55 claims pass, distance to the paper's numbers 1.724
# (literature defaults: 26 of 55). The search below scored it against the catalogue's 43
# claims of the time: 30 of 43, distance 1.515 (literature defaults: 21 of 43).
# Fails: fig13_stall_part_of_cycle, fig14_eta_interior_optimum, fig15_fx_negative_below_3hz, fig15_fx_rise_then_fall, fig16_best_a1_25_30, fig16_fz_falls_a1_above_a2, fig17_fz_contrasts_fx, fig18_fz_falls_with_v, fig19_best_fx_180, fig19_best_fz_180, fig20_best_eta_2deg, table3_eta_042, table3_thrust_higher, fig22_fold_eta_gain_10_percent, fig22_fold_power_10_percent, fig23_best_a2_04_06_rad, fig23_fz_rises_a2_above_a1, fig23_fz_rise_matches_fx_fall, fig23_fz_peak_08_rad
# Search: 720 evaluations, 29 generations, 1823 s.
# Produced by: ornithopter calibrate --threads 1 --full-grid --population 24 --max-evals 720 --max-seconds 6000 --out config/paper.yaml --path-csv docs/validation/calibrate_path.csv
# The search ran at the numerical defaults of its day, sim.step_s 0.000125 and
# aero.stall_sampling point (to repeat it add --set sim.step_s=0.000125 --set
# aero.stall_sampling=point); at today's (0.0005, step_mean) the scorecard is the same.
/**:
  ros__parameters:
    aero:
      stall_angle_deg: 10.43   # literature 12, bounds [8, 25]
      cl_stall: 1.198   # literature 0.8, bounds [0.5, 1.2]
      cd0: 0.02677   # literature 0.02, bounds [0.008, 0.05]
      cd_stall: 0.07477   # literature 0.05, bounds [0, 0.15]
      cd_max: 1.255   # literature 2, bounds [1.2, 2]
      lift_slope_per_rad: 3.552   # literature 4.5, bounds [3.5, 6.2832]
    wing:
      torsional_inertia_kgm: 0.0000482   # literature 0.0001, bounds [0.00002, 0.0006]
      torsion_damping_ratio: 0.124   # literature 0.05, bounds [0.01, 0.15]
    body:
      drag_area_m2: 0.004927   # literature 0.003, bounds [0.001, 0.006]
