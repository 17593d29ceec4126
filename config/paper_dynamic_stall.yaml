# Calibrated profile: the built-in literature defaults (config/ornithopter.yaml) with the
# constants the paper does not print identified against its claims (config/claims.yaml);
# bounds and their sources: docs/parameters.md; results: docs/validation.md.
# Full-grid scorecard: 31 of 43 claims pass, distance to the paper's numbers 1.651
# (start config/paper.yaml: 30 of 43).
# Fails: fig13_stall_part_of_cycle, fig14_eta_interior_optimum, fig15_fx_negative_below_3hz, fig15_eta_peak_4hz, fig15_fx_rise_then_fall, fig16_best_a1_25_30, fig17_best_eta_a2_40, fig17_fz_contrasts_fx, fig20_best_eta_2deg, table3_eta_042, table3_thrust_higher, fig23_fz_rises_a2_above_a1
# Search: 408 evaluations, 16 generations, 1534 s.
# Produced by: ornithopter calibrate config/paper.yaml --dynamic-stall --bound aero.stall_angle_deg=8:15 --threads 2 --full-grid --population 24 --max-evals 720 --max-seconds 1500 --out config/paper_dynamic_stall.yaml --path-csv docs/validation/calibrate_dynamic_stall_path.csv
# The search ran at the numerical defaults of its day, sim.step_s 0.000125 and
# aero.stall_sampling point, which the profile keeps (its lagged separation needs the short
# step: docs/convergence.md); to repeat it add --set sim.step_s=0.000125 --set aero.stall_sampling=point.
/**:
  ros__parameters:
    aero:
      stall_angle_deg: 12.85   # literature 12, bounds [8, 25]
      cl_stall: 1.193   # literature 0.8, bounds [0.5, 1.2]
      cd0: 0.04252   # literature 0.02, bounds [0.008, 0.05]
      cd_stall: 0.07118   # literature 0.05, bounds [0, 0.15]
      cd_max: 1.834   # literature 2, bounds [1.2, 2]
      lift_slope_per_rad: 3.545   # literature 4.5, bounds [3.5, 6.2832]
      separation_lag_chords: 1.914   # literature 0, bounds [0, 4]
      stall_sampling: point   # the search's setting (its scorecard was made at it)
    wing:
      torsional_inertia_kgm: 0.0000454   # literature 0.0001, bounds [0.00002, 0.0006]
      torsion_damping_ratio: 0.1172   # literature 0.05, bounds [0.01, 0.15]
    body:
      drag_area_m2: 0.001814   # literature 0.003, bounds [0.001, 0.006]
    sim:
      step_s: 0.000125   # the search's setting (its scorecard was made at it)
