"""A sample's class and parameters, drawn from its own seeds: the same (seed, index) gives the same sample.

Three independent streams of ``numpy.random.SeedSequence(seed)``, each a
child by ``spawn_key`` so no stream depends on how many samples a run has,
how they are batched or which worker draws them:

- the class: sample ``i`` is in block ``b = i // C`` of the C classes, and
  block ``b``'s classes are a permutation drawn from key ``(2, b)``; so any
  ``C`` consecutive samples from a block start hold every class once and a
  run of ``N >= C`` samples holds every class (stratified);
- the design: samples ``g*K .. g*K + K-1`` (``K = samples_per_design``)
  share the design drawn from key ``(0, g)`` (depth, rods, pump, unit,
  fluid, survey), so they can run as one batch;
- the condition: key ``(1, i)``, the sample's own draws and its class's.

Derived draws (``space_file.DERIVED``) become parameters here: the taper
lengths from the design's fractions of the pump depth, the fluid level from
the submergence and the pump's TVD, a fluid pound's inflow from its target
fillage, a parted rod's depth from its fraction, the survey's stations from
its profile.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from srs_sim.model.parameters.table import WellParameters, load_parameters, parameter_specs
from srs_sim.model.rods.survey import Survey

from .card_classes import CONDITIONS
from .space_file import Draw, Space

GRAVITY = 9.81  # [m/s^2], as the model's hydrostatics
STATION_SPACING = 30.0  # [m] survey stations along a build or drop, the usual 100 ft
POLISHED_ROD_DIAMETERS = (0.03175, 0.0381, 0.0445)  # [m] 1-1/4, 1-1/2, 1-3/4 in (API Spec 11B)


@dataclass(frozen=True)
class Sample:
    """One drawn sample: ``values`` are the dotted parameters over the space's base, ``drawn`` the names and
    derived quantities it was drawn with (its labels' inputs)."""

    index: int
    class_name: str
    conditions: tuple
    values: dict
    drawn: dict

    def parameters(self, space: Space) -> WellParameters:
        return load_parameters(space.base, self.values)


def _generator(seed: int, *key: int) -> np.random.Generator:
    return np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed, spawn_key=key)))


def class_of(space: Space, seed: int, index: int) -> str:
    """The class of sample ``index`` (module docstring: stratified by blocks of the class count)."""
    names = space.class_names
    block, place = divmod(index, len(names))
    return names[int(_generator(seed, 2, block).permutation(len(names))[place])]


def _value(draw: Draw, rng: np.random.Generator):
    """One value of ``draw`` (a named option's index for rod_design, unit, survey)."""
    if draw.kind == "value":
        return draw.value
    if draw.kind == "choices":
        k = int(rng.choice(len(draw.options), p=np.asarray(draw.weights)))
        return k if draw.names else draw.options[k]
    u = rng.random()
    if draw.scale == "log":
        return float(math.exp(math.log(draw.low) + u * (math.log(draw.high) - math.log(draw.low))))
    return float(draw.low + u * (draw.high - draw.low))


def survey_stations(profile: str, parts: dict, pump_depth: float) -> tuple:
    """(measured depths [m], inclinations [deg]) of a vertical, J or S profile reaching past the pump.

    J: vertical to ``kick_off``, a build of ``build_rate`` deg per 30 m to
    ``hold_inclination``, then a hold. S: the J's build, a hold of
    ``hold_length``, then a drop of ``drop_rate`` to ``final_inclination``
    and a hold to the pump.
    """
    md, inc = [0.0], [0.0]
    end = pump_depth + STATION_SPACING
    if profile == "vertical":
        return (0.0, end), (0.0, 0.0)

    def turn_to(target: float, rate: float) -> None:
        while abs(inc[-1] - target) > 1e-9 and md[-1] < end:
            step = min(rate, abs(target - inc[-1]))
            md.append(md[-1] + STATION_SPACING * step / rate)
            inc.append(inc[-1] + math.copysign(step, target - inc[-1]))

    if parts["kick_off"] > 0.0:
        md.append(min(parts["kick_off"], end))
        inc.append(0.0)
    turn_to(parts["hold_inclination"], parts["build_rate"])
    if profile == "s" and md[-1] < end:
        md.append(min(md[-1] + max(parts["hold_length"], 1.0), end))
        inc.append(inc[-1])
        turn_to(parts["final_inclination"], parts["drop_rate"])
    if md[-1] < end:
        md.append(end)
        inc.append(inc[-1])
    return tuple(md), tuple(inc)


def _table_value(key: str, value):
    spec = parameter_specs()[key]
    return (value,) if isinstance(spec.default, tuple) and not isinstance(value, (list, tuple)) else value


def draw_sample(space: Space, seed: int, index: int) -> Sample:
    """The sample ``index`` of the library of ``seed`` over ``space`` (module docstring)."""
    class_name = class_of(space, seed, index)
    card_class = space.classes[class_name]
    design_rng = _generator(seed, 0, index // space.samples_per_design)
    own_rng = _generator(seed, 1, index)
    chosen: dict = {}
    for draw in space.design.values():
        chosen[draw.key] = (draw, _value(draw, design_rng))
    for draws in (space.condition, card_class.draws):  # the class's own draws win over the space's
        for draw in draws.values():
            chosen[draw.key] = (draw, _value(draw, own_rng))
    values = dict(space.fixed)
    for key, (draw, value) in chosen.items():
        if key not in ("rod_design", "unit", "survey") and key in parameter_specs():
            values[key] = _table_value(key, value)
    for condition in card_class.conditions:
        values.update(dict(CONDITIONS[condition].sets))
    drawn = {"class": class_name}
    base = load_parameters(space.base, {})

    def current(key):
        return values[key] if key in values else base.get(key)

    if "unit" in chosen:
        draw, k = chosen["unit"]
        drawn["unit"] = draw.names[k]
        values.update({key: _table_value(key, v) for key, v in draw.options[k]["values"].items()})
    depth = float(current("well.pump_depth"))
    if "rod_design" in chosen:
        draw, k = chosen["rod_design"]
        option = draw.options[k]
        drawn["rod_design"] = draw.names[k]
        lengths = [round(f * depth, 3) for f in option["fractions"]]
        lengths[-1] = round(depth - sum(lengths[:-1]), 6)
        tapers = len(lengths)
        values.update({"rod_string.section_lengths": tuple(lengths),
                       "rod_string.section_diameters": option["diameters"],
                       "rod_string.section_youngs_moduli": (2.1e11,) * tapers,  # steel rods, as #62-39
                       "rod_string.section_densities": (7850.0,) * tapers,
                       "rod_string.section_masses_per_length": ()})
        top = option["diameters"][0]
        values["wellhead.polished_rod_diameter"] = next(d for d in POLISHED_ROD_DIAMETERS if d >= top)
    survey = None
    if "survey" in chosen:
        draw, k = chosen["survey"]
        option = draw.options[k]
        drawn["survey"] = draw.names[k]
        parts = {name: _value(part, own_rng if "survey" in card_class.draws else design_rng)
                 for name, part in option["ranges"].items()}
        md, inc = survey_stations(option["profile"], parts, depth)
        if option["profile"] == "vertical":
            values.update({"survey.measured_depths": (), "survey.inclinations": (), "survey.azimuths": ()})
        else:
            values.update({"survey.measured_depths": md, "survey.inclinations": inc,
                           "survey.azimuths": (0.0,) * len(md)})
            survey = Survey.from_stations(md, inc, (0.0,) * len(md))
    pump_tvd = depth if survey is None else min(float(survey.tvd(depth)), depth)
    drawn["pump_tvd"] = pump_tvd
    below = chosen.get("perforations_below_pump")
    if below is not None:
        values["reservoir.mid_perforation_depth"] = depth + below[1]
    if "fluid_pound" in card_class.conditions:
        values["well.dynamic_fluid_level"] = pump_tvd
        fill, drawdown = chosen["fill_target"][1], chosen["inflow_drawdown"][1]
        perforations = float(current("reservoir.mid_perforation_depth"))
        rho = float(current("fluid.density"))
        # Level at the pump: intake at casing pressure, the liquid below the pump in the hole (TVD of the
        # perforations continued straight below the survey, as the model takes it).
        perforation_tvd = pump_tvd + (perforations - depth) * (
            1.0 if survey is None else float(survey.tvd_beyond(perforations) - pump_tvd) / (perforations - depth))
        p_wf = float(current("wellhead.casing_pressure")) + rho * GRAVITY * (perforation_tvd - pump_tvd)
        displacement = (math.pi / 4.0 * float(current("pump.plunger_diameter")) ** 2
                        * float(current("drive.stroke_length")) * float(current("drive.spm")) / 60.0)
        values["reservoir.pressure"] = p_wf + drawdown
        values["reservoir.productivity_index"] = fill * displacement / drawdown
        drawn.update(fill_target=fill, inflow_drawdown=drawdown)
    elif "submergence" in chosen:
        submergence = min(chosen["submergence"][1], pump_tvd)
        values["well.dynamic_fluid_level"] = pump_tvd - submergence
        drawn["submergence"] = submergence
    if "parted_rod" in card_class.conditions:
        fraction = chosen["parted_rod_fraction"][1]
        values["faults.parted_rod_depth"] = round(fraction * depth, 3)
        drawn["parted_rod_fraction"] = fraction
    return Sample(index, class_name, card_class.conditions, values, drawn)
