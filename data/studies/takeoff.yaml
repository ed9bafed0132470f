# The takeoff study of the reference paper (Sec. IV) on the shipped HALE: hale study --out DIR.
# Format: docs/study.md. Paths are relative to this file.
name: takeoff
scenario: ../scenarios/takeoff.yaml
campaign: ../campaigns/takeoff.yaml

linearize:
  order: 12          # residualised analysis model (docs/linearize.md, Model reduction)
  reduction: groups  # or balanced: one projection balancing the IQC problem's channels
  grid_s: 0.05

iqc:
  threads: 0         # 0: all cores
  design_bound: 0.51 # paper: the FCS design margins, 9 dB and 55 deg
  # Fig. 7: from start, in steps, until the bound is infeasible; then the edge is refined by
  # bisection to `resolution` (the paper reduced its step near the failure region).
  bound_sweep: {start: 0.001, step: 0.1, stop: 0.99, resolution: 0.01}
  # Fig. 9b: bounds for final times release + T.
  horizons_s: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
  horizon_bound: 0.51
  # The campaign's take-off airspeed changes the trajectory itself, which the analysis about the
  # nominal trajectory does not cover: the envelope adds the bounds about the trajectories at the
  # ends of its dispersion and the largest nonlinear trajectory difference over `samples` runs
  # across it (docs/study.md). key: none for the nominal envelope alone (as the paper draws it).
  # The airspeed grid is refined until neighbouring bounds differ by less than `tolerance` (at
  # most grid_points trajectories); the trajectory term also flies the derivative factors' corners.
  trajectory_cover: {key: scenario.initial.veas_mps, samples: 21, tolerance: 0.02, grid_points: 17}
  # The covered bound: the campaign's C_malpha and C_mq factors as static real blocks beside the
  # disk (docs/study.md, What each bound covers); false: the paper's set only.
  parameter_cover: true
  # Fig. 8: the worst-case wind at a small bound, replayed in the nonlinear simulation.
  replay_bound: 0.001

# The lower bounds beside the IQC bounds (docs/worstcase.md): the worst-case search in the
# nonlinear simulation at the design b over the wind (L2 ball and 1-cos family) and the elevator
# disk Delta, then with the covered airspeed and with every campaign parameter; at other_bounds
# further b of the sweep over the wind and Delta. Wind: piecewise linear on `nodes` points; the
# 1-cos family on a grid of gust_grid gradients x gust_grid starts, both signs.
lower_bounds: {enabled: true, other_bounds: 4, nodes: 41, iterations: 4, gust_grid: 7}

monte_carlo:
  runs: 1000         # the campaign's own count unless set here

claims:
  replay_tolerance: 0.15   # |replayed deviation - bound| / bound at replay_bound

# The reference paper's numbers, printed beside this project's in report.md.
paper:
  design_bound: 0.51
  design_bound_m: 4.0
  largest_feasible_bound: 0.53
  impact_bound: 0.54
  impact_margins: "10 dB, 57 deg"
  small_bound_m: 4.1
  replay_deviation_m: 3.8
  bound_runtime: "about 150 s on 16 cores"
  sweep_runtime: "up to 30 min on 16 cores"
  monte_carlo_runtime: "about 1 h on 16 cores"
  chain_runtime: "about 1.5 h on 16 cores"
