# The takeoff of the reference paper (Sec. IV): trimmed on the launch trailer at sea level at the
# take-off EAS, throttle to climb power between 4 s and 7 s, release and rotation to the climb
# attitude at 5 s, FLIGHT PATH mode with the EAS reference and manual thrust, optional wind from
# 8 s, end at 15 s.
aircraft: ../hale/aircraft.yaml
fcs: ../hale/fcs.yaml
initial:
  veas_mps: 10.0
  altitude_m: 1.5       # CG height on the trailer
  gamma_deg: 0.0
  on_trailer: true
timeline:
  release_s: 5.0
  end_s: 15.0
  rotation: {time_s: 5.0, pitch_deg: 7.0}
  throttle: {start_s: 4.0, end_s: 7.0, target: 0.9}
mode: flight_path
wind:
  enabled: false
  gust: {gradient_m: 20.0, energy_m3ps2: 1.2, start_s: 8.0, direction: up, sign: 1}  # sign -1: down
sensors:
  noise: true
  seed: 1
solver:
  # Explicit Runge-Kutta (Cash-Karp 5(4)) restarted at every FCS sample: the commands jump
  # there, and a one-step method restarts at full order (docs/physics.md, "Integration"). Against
  # a 1e-10 reference the takeoff's altitude differs by 3 um and its pitch by 1.5e-5 deg.
  method: runge_kutta
  relative_tolerance: 1.0e-4
  absolute_tolerance: 1.0e-4     # times each state's scale (tolerance_scaling: state)
  reinitialise_each_sample: true
