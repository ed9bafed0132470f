# Representative 27 m, 136 kg solar-electric HALE aircraft (see docs/aircraft-data.md for the
# source of every number). Positions are in the datum frame: origin at the wing root leading edge,
# x forward, y right, z down [m]. Angles in files are in degrees and marked _deg.
name: hale-27

reference:
  area_m2: 28.08     # wing planform area
  span_m: 27.0
  chord_m: 1.06      # mean aerodynamic chord of the tapered wing

mass:
  source: structure  # mass, CG and inertia of the structural model (lumped masses included)

surfaces:
  - name: wing
    airfoil: airfoils/hale-wing.csv
    symmetric: true
    strips_per_side: 16
    oswald_efficiency: 0.95
    attachment: beam      # strips ride on the flexible wing beam
    stations:
      - {x_le_m: 0.0, y_m: 0.0, z_m: 0.0, chord_m: 1.30, twist_deg: 1.0}
      - {x_le_m: 0.0, y_m: 13.5, z_m: 0.0, chord_m: 0.78, twist_deg: -1.0}
    control: {name: aileron, span_start_m: 9.0, span_end_m: 13.0, chord_fraction: 0.25,
              antisymmetric: true}
  - name: horizontal_tail
    airfoil: airfoils/tail-symmetric.csv
    symmetric: true
    strips_per_side: 4
    oswald_efficiency: 0.9
    attachment: rigid     # rides on the fuselage, rigidly attached to the wing centre
    stations:
      - {x_le_m: -5.70, y_m: 0.0, z_m: -0.25, chord_m: 0.60}
      - {x_le_m: -5.70, y_m: 2.5, z_m: -0.25, chord_m: 0.60}
    control: {name: elevator, span_start_m: 0.0, span_end_m: 2.5, chord_fraction: 0.35}
  - name: vertical_tail
    airfoil: airfoils/tail-symmetric.csv
    symmetric: false
    strips_per_side: 4
    oswald_efficiency: 0.9
    attachment: rigid
    stations:
      - {x_le_m: -5.60, y_m: 0.0, z_m: -0.10, chord_m: 0.80}
      - {x_le_m: -5.75, y_m: 0.0, z_m: -1.50, chord_m: 0.55}
    control: {name: rudder, span_start_m: 0.1, span_end_m: 1.4, chord_fraction: 0.35}

aerodynamics:
  ground_effect: true
  unsteady: false   # quasi-steady strips; true: Wagner/Kuessner lags, apparent mass (docs/physics.md)
  downwash: {surface: horizontal_tail, source: wing, factor: 1.0}
  fuselage_drag_area_m2: 0.06     # fuselage boom, nose pod and motor pods: C_D * S
  fuselage_drag_point_m: [-1.0, 0.0, 0.0]

structure: structure.yaml
propulsion: propulsion.yaml
actuators: actuators.yaml
sensors: sensors.yaml

imu_position_m: [0.6, 0.0, 0.05]  # inertial and air-data sensors in the nose pod
ground_clearance_m: 0.3           # CG height at which the airframe touches the ground

# Dispersion handles, 1 = nominal (docs/physics.md, "Uncertainty handles").
uncertainty:
  cm_alpha_factor: 1.0
  cm_q_factor: 1.0
  cl_alpha_factor: 1.0
  cd0_factor: 1.0
  stiffness_factor: 1.0
  damping_factor: 1.0
  actuator_bandwidth_factor: 1.0

loads:
  stations_y_m: [0.0, 3.5, 7.0, 10.5]   # right-wing cuts for bending moment, shear and torsion
