# Free flight from trim at the take-off speed, well above ground effect, controls held at trim and
# calm air: the aircraft must stay at its trim (a check of trim and integration).
aircraft: ../hale/aircraft.yaml
fcs: none
initial:
  veas_mps: 10.0
  altitude_m: 100.0
  gamma_deg: 0.0
timeline:
  end_s: 15.0
sensors:
  noise: false
output:
  decimation: 5       # 0.1 s
solver:
  # Explicit Runge-Kutta (Cash-Karp 5(4)) restarted at every FCS sample: the commands jump
  # there, and a one-step method restarts at full order (docs/physics.md, "Integration"). Against
  # a 1e-10 reference the takeoff's altitude differs by 3 um and its pitch by 1.5e-5 deg.
  method: runge_kutta
  relative_tolerance: 1.0e-4
  absolute_tolerance: 1.0e-4     # times each state's scale (tolerance_scaling: state)
  reinitialise_each_sample: true
