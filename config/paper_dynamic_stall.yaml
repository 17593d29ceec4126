# Calibrated profile: the built-in literature defaults (config/ornithopter.yaml) with the
# constants the paper does not print identified against its claims (config/claims.yaml);
# bounds and their sources: docs/parameters.md; results: docs/validation.md.
# Full-grid scorecard: 40 of 55 claims pass, distance to the paper's numbers 1.604.
# The searches below scored it against the catalogue's 43 claims of the time: 34 of 43,
# distance 1.338 (the first from the previous config/paper_dynamic_stall.yaml, 31 of 43,
# reached 34; the second refined its profile, 34 of 43 at distance 1.384).
# Fails: fig13_stall_part_of_cycle, fig14_eta_interior_optimum, fig15_fx_negative_below_3hz, fig16_best_a1_25_30, fig16_fz_falls_a1_above_a2, fig17_fz_contrasts_fx, fig18_fz_falls_with_v, fig19_best_fz_180, fig20_best_eta_2deg, table3_thrust_higher, fig22_fold_eta_gain_10_percent, fig22_fold_power_10_percent, fig23_fz_rises_a2_above_a1, fig23_fz_rise_matches_fx_fall, fig23_fz_peak_08_rad
# Searches: 7680 evaluations, 159 generations, 2711 s; then 4288 evaluations, 133
# generations, 1403 s (two threads, full grids).
# Produced by: ornithopter calibrate config/paper_dynamic_stall.yaml --dynamic-stall --bound aero.stall_angle_deg=8:15 --threads 2 --full-grid --population 48 --max-evals 12000 --max-seconds 2700 --seed 3 --set sim.step_s=0.000125 --set aero.stall_sampling=point --out config/paper_dynamic_stall.yaml --path-csv docs/validation/calibrate_dynamic_stall_path.csv
# then: ornithopter calibrate config/paper_dynamic_stall.yaml --dynamic-stall --bound aero.stall_angle_deg=8:15 --threads 2 --full-grid --population 32 --max-evals 6000 --max-seconds 1400 --seed 4 --radius 0.2 --set sim.step_s=0.000125 --set aero.stall_sampling=point --out config/paper_dynamic_stall.yaml --path-csv docs/validation/calibrate_dynamic_stall_refine_path.csv
# The searches ran at sim.step_s 0.000125 and aero.stall_sampling point, which the profile
# keeps; it scores the same at the defaults (docs/convergence.md, "The lagged separation").
/**:
  ros__parameters:
    aero:
      stall_angle_deg: 14.26   # literature 12, bounds [8, 25]
      cl_stall: 1.119   # literature 0.8, bounds [0.5, 1.2]
      cd0: 0.01759   # literature 0.02, bounds [0.008, 0.05]
      cd_stall: 0.07179   # literature 0.05, bounds [0, 0.15]
      cd_max: 1.716   # literature 2, bounds [1.2, 2]
      lift_slope_per_rad: 4.285   # literature 4.5, bounds [3.5, 6.2832]
      separation_lag_chords: 2.737   # literature 0, bounds [0, 4]
      stall_sampling: point   # the search's setting (its scorecard was made at it)
    wing:
      torsional_inertia_kgm: 0.00005327   # literature 0.0001, bounds [0.00002, 0.0006]
      torsion_damping_ratio: 0.1332   # literature 0.05, bounds [0.01, 0.15]
    body:
      drag_area_m2: 0.005584   # literature 0.003, bounds [0.001, 0.006]
    sim:
      step_s: 0.000125   # the search's setting (its scorecard was made at it)
