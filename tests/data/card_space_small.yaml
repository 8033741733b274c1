# A small card space for the tests: a 600 m well of 3/4 in rods, 20 m elements, every class of
# issue #25 with sizes large enough that each label's closed form is well above the model's noise.
strokes: {min: 3, max: 25, reason: "as config/card_space.yaml"}
card_samples: 128
samples_per_design: 1
fixed:
  well.pump_depth: {value: 600.0, reason: "a shallow well: short strings run fast"}
  rod_string.section_lengths: {value: [600.0], reason: "one taper"}
  rod_string.section_diameters: {value: [0.01905], reason: "3/4 in rods"}
  rod_string.section_youngs_moduli: {value: [2.1e11], reason: "steel"}
  rod_string.section_densities: {value: [7850.0], reason: "steel"}
  rod_string.element_length: {value: 20.0, reason: "30 elements: fast"}
  reservoir.mid_perforation_depth: {value: 700.0, reason: "100 m below the pump"}
  reservoir.inflow: {value: none, reason: "the level stays where drawn"}
  pump.plunger_diameter: {value: 0.0381, reason: "1-1/2 in"}
  drive.spm: {value: 8.0, reason: "a short well runs fast"}
  drive.stroke_length: {value: 2.0, reason: "a short stroke"}
  fluid.density: {value: 900.0, reason: "an oil"}
design:
  wellhead.tubing_pressure: {range: [3.0e5, 6.0e5], reason: "some spread"}
condition:
  submergence: {range: [200.0, 250.0], reason: "a well-covered intake"}
  pump.gas_liquid_ratio: {value: 0.0, reason: "no free gas unless the class has it"}
classes:
  full_pump: {reason: no fault}
  fluid_pound:
    reason: level at the pump
    fill_target: {range: [0.4, 0.6], reason: "a clear pound"}
    inflow_drawdown: {range: [2.0e6, 3.0e6], reason: "some spread"}
  gas_interference:
    reason: free gas
    pump.gas_liquid_ratio: {range: [0.4, 0.6], reason: "clear interference"}
  gas_lock:
    reason: a slug at low intake pressure
    faults.gas_slug_ratio: {range: [40.0, 60.0], reason: "nearly all gas"}
    submergence: {range: [2.0, 5.0], reason: "intake at casing pressure"}
    pump.spacing: {range: [1.0, 1.2], reason: "a large unswept volume"}
  traveling_valve_leak:
    reason: a cut travelling valve
    faults.traveling_valve_leak_area: {range: [1.0e-6, 1.5e-6], reason: "a 1.2 mm orifice"}
  standing_valve_leak:
    reason: a cut standing valve
    faults.standing_valve_leak_area: {range: [1.0e-6, 1.5e-6], reason: "a 1.2 mm orifice"}
  worn_pump:
    reason: worn
    faults.worn_pump_clearance: {range: [3.0e-4, 4.0e-4], reason: "clearly worn"}
  pump_tagging:
    reason: spaced at bottom; a fast stroke, whose overtravel reaches below the static bottom
    strokes: 6                    # a transient class: the impact at the cage need not settle to one periodic card
    drive.spm: {range: [11.5, 12.5], reason: "the rods' overtravel grows with the stroke rate"}
    drive.stroke_length: {range: [2.9, 3.1], reason: "and with the stroke"}
  parted_rod:
    reason: a break
    parted_rod_fraction: {range: [0.3, 0.7], reason: "mid string"}
  unanchored_tubing: {reason: free tubing}
  heavy_rod_friction:
    reason: a J well with guided rods
    survey:
      reason: "a strong build"
      choices:
        j_profile: {profile: j, kick_off: [100.0, 150.0], build_rate: [5.0, 6.0], hold_inclination: [35.0, 40.0], reason: "as deviated_demo.yaml"}
    rod_string.section_friction_coefficients: {range: [0.4, 0.5], reason: "guided rods"}
  fluid_pound+unanchored_tubing:
    reason: both
    fill_target: {range: [0.4, 0.6], reason: "as fluid_pound"}
    inflow_drawdown: {range: [2.0e6, 3.0e6], reason: "as fluid_pound"}
