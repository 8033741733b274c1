"""One sample run to its periodic steady state, and its row: the cards and the labels that are the model's truth.

The run stops when a stroke differs from the one before by less than
``numerics.steady_state_tolerance`` (the model's own rule,
``steady_state.StrokeTracker``) after at least ``min_strokes``, or after
``max_strokes`` (then ``steady`` is false). The row holds the last stroke:

- the surface card (polished-rod position above the stroke's bottom [m],
  load [N]), the true pump card (plunger position [m], pump load [N]) and
  the diagnosed downhole card (``srs_sim.diagnostics``: Everitt-Jennings,
  the deviated-well form where a survey deviates the hole; the controller's
  view), each resampled at ``card_samples`` equal times over the stroke;
- the labels: the class and its conditions, the fault sizes, the fillage
  (liquid taken in through the standing valve over A_p times the plunger
  stroke: the pump's truth), the fillage read off the true and off the
  diagnosed pump card (``diagnostics.fillage``), the free-gas fraction at
  the intake, the stroke-mean pump intake pressure and fluid level, PPRL,
  MPRL, the cage's push on a tagging plunger, the peak API net torque (a beam unit's; NaN for the harmonic drive),
  the largest taper Goodman loading, the produced liquid and the Coulomb
  friction work of the stroke;
- every parameter that made it (``parameters``, JSON of every table value).
"""

from __future__ import annotations

import json
import math

import numpy as np

from srs_sim.diagnostics.card_comparison import resample_stroke
from srs_sim.diagnostics.deviated_card import deviated_downhole_card, deviated_from_parameters
from srs_sim.diagnostics.downhole_card import downhole_card, from_parameters
from srs_sim.diagnostics.fillage import pump_fillage
from srs_sim.model.drive.stroke_loading import build_stroke_loading
from srs_sim.model.parameters.table import WellParameters, parameter_specs
from srs_sim.model.pump.pump_chamber import TAG_STIFFNESS_DEFAULT
from srs_sim.model.well.simulation import Simulation

from .sample_draw import Sample

FAULT_KEYS = ("faults.worn_pump_clearance", "faults.traveling_valve_leak_area", "faults.standing_valve_leak_area",
              "faults.gas_slug_ratio", "faults.parted_rod_depth")


def run_to_steady(sim: Simulation, min_strokes: int, max_strokes: int, exact_strokes: int | None = None):
    """(last stroke, strokes run, steady) of ``sim`` run stroke by stroke (module docstring); with
    ``exact_strokes`` (a transient class) exactly that many, ``steady`` as the last stroke's difference says."""
    tolerance = sim.params.numerics.steady_state_tolerance
    stroke = None
    for run in range(1, (exact_strokes or max_strokes) + 1):
        stroke = sim.run(strokes=1)[-1]
        del sim.trackers[0].strokes[:-1]  # only the last is compared with the next
        if exact_strokes is None and run >= min_strokes and stroke.difference < tolerance:
            return stroke, run, True
    return stroke, run, bool(stroke.difference < tolerance)


def _fillage(position, load) -> float:
    try:
        return float(pump_fillage(position=position, load=load).fillage)
    except ValueError:  # a card without load transfer (a parted rod, a gas lock) has no valve events
        return math.nan


def _jsonable(value):
    return list(value) if isinstance(value, tuple) else value


def diagnosed_card(params: WellParameters, dt: float, position: np.ndarray, load: np.ndarray):
    """(plunger position [m], pump load [N], error text) the controller's diagnostic reads off the surface card."""
    try:
        if params.survey.measured_depths:
            card = deviated_downhole_card(position, load, dt, **deviated_from_parameters(params))
        else:
            card = downhole_card(position, load, dt, **from_parameters(params))
    except (ValueError, RuntimeError) as exc:
        return np.full_like(position, np.nan), np.full_like(load, np.nan), str(exc)
    return np.asarray(card.position, float), np.asarray(card.load, float), ""


def card_row(sample: Sample, params: WellParameters, sim: Simulation, stroke, strokes: int, steady: bool,
             card_samples: int) -> dict:
    """The row of ``sample`` from its last stroke (module docstring)."""
    plunger_area = math.pi * params.pump.plunger_diameter ** 2 / 4.0
    dt, surface_position, surface_load, pump_position, pump_load = resample_stroke(stroke, card_samples)
    surface_position = surface_position - surface_position.min()
    diagnosed_position, diagnosed_load, diagnosis_error = diagnosed_card(params, dt, surface_position, surface_load)
    loading = build_stroke_loading(params, sim.drive).values(stroke)
    goodman = [v for k, v in loading.items() if k.endswith("_goodman_loading")]
    gas_ratio = params.faults.gas_slug_ratio if params.faults.gas_slug_ratio > 0.0 else params.pump.gas_liquid_ratio
    row = {
        "index": sample.index, "class": sample.class_name, "conditions": list(sample.conditions),
        "surface_position": surface_position, "surface_load": surface_load,
        "pump_position": pump_position, "pump_load": pump_load,
        "diagnosed_position": diagnosed_position, "diagnosed_load": diagnosed_load,
        "diagnosis_error": diagnosis_error, "card_dt": dt, "period": stroke.duration,
        "fillage": stroke.fillage(plunger_area),
        "pump_card_fillage": _fillage(pump_position, pump_load),
        "diagnosed_fillage": _fillage(diagnosed_position, diagnosed_load) if not diagnosis_error else math.nan,
        "gas_fraction": gas_ratio / (1.0 + gas_ratio),
        "pump_intake_pressure": float(np.mean(stroke.intake_pressure)),
        "fluid_level": float(np.mean(stroke.fluid_level)),
        "pprl": stroke.peak_load, "mprl": stroke.min_load,
        "peak_torque": float(loading.get("peak_net_torque", math.nan)),
        "goodman_loading": float(max(goodman)),
        "produced_liquid": stroke.discharged_liquid(plunger_area),
        "intake_liquid": stroke.intake_liquid(plunger_area),
        "plunger_stroke": stroke.plunger_stroke,
        "friction_energy": stroke.friction_energy,
        "steady": steady, "strokes": strokes, "stroke_difference": float(stroke.difference),
        "tubing_anchored": params.tubing.anchored, "pump_tagging": params.faults.pump_tagging,
        # The cage's largest push on a tagging plunger: its stiff contact (pump_chamber) times how far the
        # plunger, spaced at its lowest position (plunger position 0), reaches below it; 0 = it never touched.
        "tag_contact_force": (TAG_STIFFNESS_DEFAULT * max(0.0, -float(np.min(stroke.plunger_position)))
                              if params.faults.pump_tagging else 0.0),
        "unit": sample.drawn.get("unit", params.drive.mode), "rod_design": sample.drawn.get("rod_design", ""),
        "survey": sample.drawn.get("survey", "vertical" if not params.survey.measured_depths else "given"),
        "pump_depth": params.well.pump_depth, "pump_tvd": sample.drawn.get("pump_tvd", params.well.pump_depth),
        "plunger_diameter": params.pump.plunger_diameter, "spm": params.drive.spm,
        "stroke_length": params.drive.stroke_length, "fluid_density": params.fluid.density,
        "parameters": json.dumps({name: _jsonable(params.get(name)) for name in parameter_specs()}),
    }
    for key in FAULT_KEYS:
        row[key.split(".", 1)[1]] = float(params.get(key))
    return row


def run_sample(sample: Sample, params: WellParameters, min_strokes: int, max_strokes: int,
               card_samples: int, exact_strokes: int | None = None) -> dict:
    """Run ``sample`` alone from statics to its steady state (or ``exact_strokes``) and return its row."""
    sim = Simulation(params)
    stroke, strokes, steady = run_to_steady(sim, min_strokes, max_strokes, exact_strokes)
    return card_row(sample, params, sim, stroke, strokes, steady, card_samples)
