# The default space of srs-sim dataset (issue #25): what the card library draws from.
# Every range carries its source or reason; each is checked against the parameter table's
# own range (srs_sim/model/parameters/table.py) when the file is read, never restated here.
# What a key means: srs_sim/dataset/space_file.py; how a sample is drawn: sample_draw.py.
base: well_62_39.yaml              # every parameter not drawn here is #62-39's (the paper's well)
strokes:
  min: 3                           # a card from statics settles in 3-5 strokes (steady_cards.py)
  max: 30                          # a sample not steady by then is written with steady = false
  reason: the model's own steady-state rule (numerics.steady_state_tolerance between successive strokes)
card_samples: 200                  # each card resampled at 200 equal times: the diagnostic's accuracy (downhole_card.py Notes)
samples_per_design: 4              # four samples of one design in a row: twins that can batch
fixed:
  rod_string.element_length: {value: 10.0, reason: "10 m elements (pump_off_demo.yaml's choice): 2.5x fewer nodes than #62-39's 4 m, the card's shape unchanged at the stroke rates drawn"}
  reservoir.inflow: {value: none, reason: "the level stays where drawn (a steady card); fluid_pound sets its own linear inflow"}
design:
  well.pump_depth: {range: [600.0, 2000.0], source: "shallow to medium beam-pumped wells; the paper's well is at 2000 m"}
  rod_design:
    source: "API RP 11L rod numbers (eighths of an inch, top and bottom taper); the fractions are near API RP 11L Table 4's for a 1-1/2 in plunger, rounded (not copied from the table)"
    choices:
      api_66: {diameters: [0.01905], fractions: [1.0], source: "3/4 in steel rods only"}
      api_76: {diameters: [0.0222, 0.01905], fractions: [0.3, 0.7], source: "7/8 over 3/4 in"}
      api_86: {diameters: [0.0254, 0.0222, 0.01905], fractions: [0.25, 0.3, 0.45], source: "1 over 7/8 over 3/4 in"}
    weights: [0.3, 0.45, 0.25]
  pump.plunger_diameter: {choices: [0.03175, 0.0381, 0.04445], source: "API 11AX insert-pump bores 1-1/4, 1-1/2 and 1-3/4 in"}
  drive.spm: {range: [4.0, 9.0], source: "usual beam-unit rates; the paper's well runs at 4"}
  drive.stroke_length: {range: [1.5, 5.0], source: "harmonic and scaled conventional units: 60-200 in strokes; a named linkage sets its own"}
  unit:
    source: "the unit kinds and linkages of srs_sim/model/drive/surface_unit/unit_presets.py, as config/*_demo.yaml run them"
    choices:
      harmonic: {values: {drive.mode: internal}, source: "the built-in harmonic polished-rod motion (batches)"}
      conventional: {values: {drive.mode: unit, unit.kind: conventional, unit.geometry: c_320d_256_120_scaled}, source: "well_62_39.yaml's C-320D-256-120 scaled to the stroke"}
      mark_ii: {values: {drive.mode: unit, unit.kind: mark_ii, unit.geometry: m_640d_365_168, drive.stroke_length: 4.2682, unit.rotation: counterclockwise, unit.counterweight_phase_angle: -2.81}, source: "config/mark_ii_demo.yaml"}
      air_balanced: {values: {drive.mode: unit, unit.kind: air_balanced, unit.geometry: a_456d_305_144, drive.stroke_length: 3.6674, unit.air_cylinder_lever_arm: 2.6, unit.crank_inertia: 3000.0, unit.beam_inertia: 40000.0}, source: "config/air_balanced_demo.yaml"}
    weights: [0.55, 0.25, 0.1, 0.1]
  fluid.density: {range: [800.0, 1050.0], source: "light crude to produced water (water_well.yaml: 1030)"}
  fluid.consistency: {range: [0.002, 0.1], scale: log, source: "Newtonian viscosities of light to medium crude at well temperature, 2-100 mPa s"}
  wellhead.tubing_pressure: {range: [2.0e5, 1.5e6], source: "flowline back-pressures of 2-15 bar"}
  perforations_below_pump: {range: [20.0, 200.0], source: "pumps set just above to well above the perforations"}
  survey:
    source: "vertical wells and the planned profiles of deviated_demo.yaml (a J) and its S variant"
    choices:
      vertical: {profile: vertical, reason: "most beam-pumped wells"}
      j_profile: {profile: j, kick_off: [150.0, 450.0], build_rate: [1.0, 3.0], hold_inclination: [10.0, 30.0], source: "deviated_demo.yaml: kick-off at 300 m, 5 deg/30 m to 40 deg; milder builds here"}
      s_profile: {profile: s, kick_off: [150.0, 350.0], build_rate: [1.0, 3.0], hold_inclination: [10.0, 25.0], hold_length: [100.0, 300.0], drop_rate: [1.0, 2.0], final_inclination: [0.0, 8.0], reason: "an S well: build, hold, drop back towards vertical above the pump"}
    weights: [0.7, 0.2, 0.1]
condition:
  submergence: {range: [60.0, 500.0], source: "a pump well covered, below the pump-off controller's reach"}
  pump.gas_liquid_ratio: {range: [0.0, 0.02], source: "little free gas at a submerged intake (#62-39: 0.013)"}
classes:
  full_pump:
    reason: submerged intake, little gas, no fault
  fluid_pound:
    reason: the level drawn down to the pump, inflow below displacement
    fill_target: {range: [0.3, 0.85], reason: "pounding a pump-off controller would act on (below about 0.85)"}
    inflow_drawdown: {range: [1.0e6, 6.0e6], reason: "a reservoir 10-60 bar above the flowing bottom-hole pressure"}
  gas_interference:
    reason: free gas at the intake fills part of the barrel
    pump.gas_liquid_ratio: {range: [0.15, 0.8], source: "gassy wells without a gas anchor: 0.1-1 m3 free gas per m3 liquid at intake"}
    submergence: {range: [30.0, 200.0], reason: "low intake pressure, where free gas matters"}
  gas_lock:
    reason: a gas slug at low intake pressure, the compression ratio too small to open the travelling valve
    faults.gas_slug_ratio: {range: [20.0, 80.0], reason: "a slug of nearly all gas"}
    submergence: {range: [2.0, 15.0], reason: "intake near casing pressure: the compression needed is the largest"}
    pump.spacing: {range: [0.8, 1.5], reason: "a pump spaced high off bottom: a large unswept volume, a small compression ratio"}
  traveling_valve_leak:
    reason: an orifice through the travelling valve
    faults.traveling_valve_leak_area: {range: [3.0e-7, 3.0e-6], scale: log, source: "a cut seat: a 0.6-2 mm orifice"}
  standing_valve_leak:
    reason: an orifice through the standing valve
    faults.standing_valve_leak_area: {range: [3.0e-7, 3.0e-6], scale: log, source: "a cut seat: a 0.6-2 mm orifice"}
  worn_pump:
    reason: a worn barrel and plunger
    faults.worn_pump_clearance: {range: [1.5e-4, 6.0e-4], source: "API fits -2 to -5 (0.05-0.13 mm) new; worn to 0.15-0.6 mm"}
  pump_tagging:
    reason: the plunger spaced at bottom, the overtravel hits the cage
  parted_rod:
    reason: the string breaks
    parted_rod_fraction: {range: [0.1, 0.9], reason: "a break anywhere along the string"}
  unanchored_tubing:
    reason: tubing free to stretch with the fluid load
  heavy_rod_friction:
    reason: a deviated hole with guided or paraffin-coated rods
    survey:
      source: "deviated_demo.yaml's J and stronger builds"
      choices:
        j_profile: {profile: j, kick_off: [150.0, 400.0], build_rate: [2.0, 5.0], hold_inclination: [25.0, 45.0], source: "deviated_demo.yaml: 5 deg/30 m to 40 deg"}
        s_profile: {profile: s, kick_off: [150.0, 300.0], build_rate: [2.0, 4.0], hold_inclination: [20.0, 35.0], hold_length: [100.0, 250.0], drop_rate: [1.0, 3.0], final_inclination: [5.0, 15.0], reason: "an S well with a strong build"}
    rod_string.section_friction_coefficients: {range: [0.3, 0.5], source: "rods with molded guides 0.3-0.35 (table), paraffin-coated up to 0.5"}
  fluid_pound+unanchored_tubing:
    reason: both, as in a pumped-off well without an anchor
    fill_target: {range: [0.3, 0.85], reason: "as fluid_pound"}
    inflow_drawdown: {range: [1.0e6, 6.0e6], reason: "as fluid_pound"}
  gas_interference+worn_pump:
    reason: both, a gassy well with an old pump
    pump.gas_liquid_ratio: {range: [0.15, 0.8], source: "as gas_interference"}
    submergence: {range: [30.0, 200.0], reason: "as gas_interference"}
    faults.worn_pump_clearance: {range: [1.5e-4, 6.0e-4], source: "as worn_pump"}
  fluid_pound+traveling_valve_leak:
    reason: both, a pumped-off well with a cut travelling valve
    fill_target: {range: [0.3, 0.85], reason: "as fluid_pound"}
    inflow_drawdown: {range: [1.0e6, 6.0e6], reason: "as fluid_pound"}
    faults.traveling_valve_leak_area: {range: [3.0e-7, 3.0e-6], scale: log, source: "as traveling_valve_leak"}
