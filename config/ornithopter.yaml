# Ornithopter suite parameters (ROS 2 parameter file). Every node reads its part.
# Units are in the key names; sources of every default: docs/parameters.md.
# Node-specific entries (e.g. `/left/motor:`) may follow and override `/**`.
/**:
  ros__parameters:
    sim:
      step_s: 0.0005            # coupling step h, s (convergence study: docs/convergence.md)
      duration_s: 2.0           # simulated time of `ornithopter run`, s
      realtime_factor: 0.0      # 0 = as fast as possible, 1 = real time
      steady_tolerance: 0.001   # relative change of cycle means that counts as steady
      max_cycles: 40            # cap when running to a steady cycle
      exchange_step_s: 0.0      # exchange step H, s (multiple of step_s; 0 = auto: largest <= 2 ms)
      coupling: correct         # correct | extrapolate (docs/coupling.md)
      coupling_order: 2         # extrapolation order of the efforts over H: 0, 1, 2
    flight:
      speed_mps: 6.0            # forward speed V, m/s (paper nominal)
      incidence_deg: 0.0        # wing incidence alpha0, deg (paper nominal)
      air_density_kgpm3: 1.225  # ISA sea level
      gravity_mps2: 9.80665
    kinematics:
      mode: harmonic            # harmonic | linkage
      frequency_hz: 6.0         # flapping frequency f, Hz
      amplitude_inner_deg: 30.0 # A1, deg
      amplitude_outer_deg: 30.0 # A2 (relative to the inner section), deg
      phase_deg: 180.0          # Omega, outer behind inner, deg
      fold_deg: 0.0             # mean fold angle of the outer section, deg
    drive:
      mode: ideal               # ideal | voltage | speed
      voltage_v: 7.4            # terminal voltage in voltage mode, V
      supply_limit_v: 11.1      # |V| limit; commands beyond are rejected, V
      speed_kp_v_per_radps: 0.5 # speed loop P gain, V per rad/s of crank speed error
      speed_ki_v_per_rad: 20.0  # speed loop I gain, V per rad of crank angle error
    motor:
      resistance_ohm: 1.5
      inductance_h: 0.0001
      torque_constant_nm_per_a: 0.005
      back_emf_v_per_radps: 0.005
      rotor_inertia_kgm2: 5.0e-7
      friction_nms_per_rad: 1.0e-7
      gear_ratio: 30.0
      crank_inertia_kgm2: 2.0e-6
    linkage:
      synthesize: true          # choose r1, d1, r2, pin phase, d2 from the kinematics targets
      crank_direction: forward  # forward | reverse (the crank's sense; reverse runs every stroke backwards)
      crank_radius_inner_m: 0.010081306   # r1 (synthesised for the nominal targets)
      crank_radius_outer_m: 0.0           # r2 (0: parallelogram for A2 = A1, Ω = 180°)
      pin_phase_deg: 0.0                  # outer pin ahead of the inner one
      coupler_inner_m: 0.070564886        # d1
      coupler_outer_m: 0.25               # d2
      rocker_inner_m: 0.02                # l1, from the root hinge
      rocker_outer_m: 0.074               # l2, from the mid hinge
      rocker_outer_angle_deg: -71.075355584  # arm angle from the outer section, atan2(-h, e)
      ground_offset_e_m: 0.024            # root hinge at x = -e from the crank centre
      ground_offset_h_m: 0.07             # root hinge at y = h above the crank centre
      coupler_inner_mass_kg: 0.002
      coupler_outer_mass_kg: 0.003
    wing:
      inner_length_m: 0.25
      outer_length_m: 0.25
      inner_chord_m: 0.2
      outer_chords_m: [0.2, 0.25, 0.2, 0.15, 0.1]
      leading_edge_ahead_of_cg_m: 0.02  # eq 52's d
      root_offset_m: 0.03
      inner_mass_kg: 0.012
      outer_mass_kg: 0.008
      torsion: modal            # rigid | modal
      torsional_stiffness_nm2: 0.25     # GJ, N m^2 (paper "25 N cm^2", see docs/parameters.md)
      torsional_inertia_kgm: 0.0001     # rho*Ip per length about the leading edge, kg m
      torsion_damping_ratio: 0.05       # modal damping zeta
    aero:
      projection: inflow        # inflow | paper
      lift_slope_per_rad: 4.5
      stall_angle_deg: 12.0
      cl_stall: 0.8
      cd0: 0.02
      cd_stall: 0.05
      cd_max: 2.0
      stall_blend_deg: 0.0      # smooth transition width at stall, deg (0 = eq 45-46 as printed)
      separation_lag_chords: 0.0  # dynamic stall: separation time constant, chord transit times (0 = quasi-steady)
      stall_sampling: step_mean # step_mean | point (stall crossings averaged over their step, or at its instant)
    body:
      mode: fixed               # fixed | free | longitudinal
      mass_kg: 0.4
      inertia_xx_kgm2: 0.0045
      inertia_yy_kgm2: 0.0072
      inertia_zz_kgm2: 0.0072
      drag_area_m2: 0.003
      initial_altitude_m: 10.0
    tail:
      enabled: true
      arm_m: 0.3
      area_m2: 0.008
      elevator_deg: 0.0
      cl_max: 1.0
