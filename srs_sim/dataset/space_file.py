"""SPACE.yaml: the ranges a card library draws from, each with its source or reason, checked before any run.

A space has these top-level keys (any other is refused):

``base``         a params file (relative to SPACE.yaml) the draws apply over; none: the table's defaults
``strokes``      ``{min: N, max: M}``: strokes run for a sample at least and at most to reach steady state
``card_samples`` samples of each card array, at equal times over the stroke
``samples_per_design``  consecutive samples that share one design (drawn once for them, so they can batch)
``fixed``        ``{dotted parameter: {value: v, reason: ...}}``: the same for every sample
``design``       draws shared by the samples of one design (pump depth, rods, pump, unit, survey, fluid)
``condition``    draws of every sample of its own (submergence, gas)
``classes``      ``{class name: {reason: ..., draws of that class}}``; a class name is one condition of
                 ``card_classes.CONDITIONS`` or several joined by ``+`` (a combination); ``strokes: N``
                 makes it a transient class, its samples run exactly N strokes instead of to steady state

A draw is a mapping with exactly one of ``range: [low, high]`` (optionally
``scale: log``), ``choices: [...]`` or ``{name: option}`` (optionally
``weights``) and ``value: v``, and a ``source:`` or ``reason:`` string. Its
key is a parameter of the table (``parameters/table.py``: the draw is
checked against the parameter's own range there, never restated here) or
one of :data:`DERIVED` (quantities the draw turns into parameters:
``sample_draw``). Every refusal is a :class:`SpaceError` naming the key and
what is allowed.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from typing import Any

import yaml

from srs_sim.model.parameters.parameter_declaration import ParameterError
from srs_sim.model.parameters.params_file import read_yaml
from srs_sim.model.parameters.table import parameter_specs

from .card_classes import CONDITIONS, class_conditions, missing_draws

TOP_KEYS = ("base", "strokes", "card_samples", "samples_per_design", "fixed", "design", "condition", "classes")
# Quantities a space draws that are not parameters of the table: name -> (unit, low, high, what it is).
DERIVED = {
    "submergence": ("m", 0.0, 6000.0, "liquid above the pump intake in TVD; well.dynamic_fluid_level = pump TVD - it"),
    "fill_target": ("", 0.0, 1.0, "fluid pound: the inflow a stroke, as a fraction of the plunger's displacement"),
    "inflow_drawdown": ("Pa", 1e4, 1e8, "fluid pound: reservoir.pressure minus the flowing bottom-hole pressure"),
    "perforations_below_pump": ("m", 1.0, 2000.0, "reservoir.mid_perforation_depth - well.pump_depth"),
    "parted_rod_fraction": ("", 0.0, 1.0, "parted rod: the break's depth over well.pump_depth"),
    "rod_design": ("", None, None, "the taper design: name -> {diameters: [...], fractions: [...], source}"),
    "unit": ("", None, None, "the drive: name -> {values: {dotted parameter: value}, source}"),
    "survey": ("", None, None, "the well path: name -> {profile: vertical | j | s, its ranges}"),
}
SURVEY_PROFILES = {"vertical": (), "j": ("kick_off", "build_rate", "hold_inclination"),
                   "s": ("kick_off", "build_rate", "hold_inclination", "hold_length", "drop_rate",
                         "final_inclination")}
SURVEY_UNITS = {"kick_off": ("m", 0.0, 6000.0), "build_rate": ("deg/30m", 0.1, 15.0),
                "hold_inclination": ("deg", 0.0, 89.0), "hold_length": ("m", 0.0, 6000.0),
                "drop_rate": ("deg/30m", 0.1, 15.0), "final_inclination": ("deg", 0.0, 89.0)}
DRAW_KEYS = ("range", "choices", "value", "scale", "weights", "source", "reason")


class SpaceError(ValueError):
    """A SPACE.yaml that is refused; the message names the key and what is allowed."""


@dataclass(frozen=True)
class Draw:
    """One drawn quantity: ``kind`` range (low, high, scale), choices (options, weights) or value."""

    key: str
    kind: str
    low: float = math.nan
    high: float = math.nan
    scale: str = "linear"
    options: tuple = ()
    names: tuple = ()  # for named options (rod_design, unit, survey): their names, in file order
    weights: tuple = ()
    value: Any = None
    source: str = ""


@dataclass(frozen=True)
class CardClass:
    """A class of the library: its conditions (one, or several for a combination) and its own draws."""

    name: str
    conditions: tuple
    draws: dict
    reason: str
    strokes: int | None = None  # a transient class: run exactly this many strokes (else to steady state)


@dataclass(frozen=True)
class Space:
    """A checked SPACE.yaml (module docstring)."""

    path: str
    base: str | None
    min_strokes: int
    max_strokes: int
    card_samples: int
    samples_per_design: int
    fixed: dict
    design: dict
    condition: dict
    classes: dict = field(default_factory=dict)  # name -> CardClass, in file order

    @property
    def class_names(self) -> tuple:
        return tuple(self.classes)


def _source(where: str, spec: dict) -> str:
    text = spec.get("source", spec.get("reason"))
    if not isinstance(text, str) or not text.strip():
        raise SpaceError(f"{where}: a source: or reason: string is required (where the range comes from)")
    return text.strip()


def _number(where: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise SpaceError(f"{where} = {value!r}: allowed is a finite number")
    return float(value)


def _check_against_table(where: str, key: str, value) -> None:
    """A value of the table parameter ``key``, checked by the table itself (its range, choices, type)."""
    spec = parameter_specs()[key]
    try:
        spec.coerce((value,) if isinstance(spec.default, tuple) and not isinstance(value, (list, tuple)) else value)
    except ParameterError as exc:
        raise SpaceError(f"{where}: {exc}") from None


def _check_derived(where: str, key: str, value: float) -> None:
    unit, low, high, what = DERIVED[key]
    if not low <= value <= high:
        raise SpaceError(f"{where} = {value!r}: allowed is [{low:g}, {high:g}] {unit} ({key}: {what})")


def _range(where: str, key: str, spec: dict, check) -> Draw:
    bounds = spec["range"]
    if not isinstance(bounds, list) or len(bounds) != 2:
        raise SpaceError(f"{where}.range = {bounds!r}: allowed is [low, high]")
    low, high = _number(f"{where}.range[0]", bounds[0]), _number(f"{where}.range[1]", bounds[1])
    if not low < high:
        raise SpaceError(f"{where}.range = {bounds!r}: an empty or inverted range; allowed is low < high")
    scale = spec.get("scale", "linear")
    if scale not in ("linear", "log"):
        raise SpaceError(f"{where}.scale = {scale!r}: allowed is linear or log")
    if scale == "log" and low <= 0.0:
        raise SpaceError(f"{where}.range = {bounds!r} with scale: log: allowed is low > 0")
    check(f"{where}.range[0]", low)
    check(f"{where}.range[1]", high)
    return Draw(key, "range", low=low, high=high, scale=scale, source=_source(where, spec))


def _weights(where: str, spec: dict, count: int) -> tuple:
    weights = spec.get("weights")
    if weights is None:
        return (1.0 / count,) * count
    if not isinstance(weights, list) or len(weights) != count:
        raise SpaceError(f"{where}.weights = {weights!r}: allowed is one weight per choice ({count})")
    values = [_number(f"{where}.weights[{i}]", w) for i, w in enumerate(weights)]
    if min(values) < 0.0 or sum(values) <= 0.0:
        raise SpaceError(f"{where}.weights = {weights!r}: allowed are weights >= 0 with a positive sum")
    return tuple(w / sum(values) for w in values)


def _named_option(where: str, key: str, name: str, option) -> dict:
    """An option of rod_design, unit or survey, checked."""
    if not isinstance(option, dict):
        raise SpaceError(f"{where}.{name} = {option!r}: allowed is a mapping")
    if key == "rod_design":
        _unknown(f"{where}.{name}", option, ("diameters", "fractions", "source", "reason"))
        diameters, fractions = option.get("diameters"), option.get("fractions")
        if not (isinstance(diameters, list) and isinstance(fractions, list) and diameters
                and len(diameters) == len(fractions)):
            raise SpaceError(f"{where}.{name}: allowed is diameters: [...] and fractions: [...], one per taper")
        for i, d in enumerate(diameters):
            _check_against_table(f"{where}.{name}.diameters[{i}]", "rod_string.section_diameters",
                                 _number(f"{where}.{name}.diameters[{i}]", d))
        total = sum(_number(f"{where}.{name}.fractions[{i}]", f) for i, f in enumerate(fractions))
        if min(fractions) <= 0.0 or abs(total - 1.0) > 1e-6:
            raise SpaceError(f"{where}.{name}.fractions = {fractions!r}: allowed are positive fractions adding up to 1")
        return dict(diameters=tuple(float(d) for d in diameters), fractions=tuple(float(f) for f in fractions),
                    source=_source(f"{where}.{name}", option))
    if key == "unit":
        _unknown(f"{where}.{name}", option, ("values", "source", "reason"))
        values = option.get("values")
        if not isinstance(values, dict) or not values:
            raise SpaceError(f"{where}.{name}.values: allowed is a mapping of dotted parameters to values")
        for dotted, value in values.items():
            _parameter_key(f"{where}.{name}.values", dotted)
            _check_against_table(f"{where}.{name}.values.{dotted}", dotted, value)
        return dict(values=dict(values), source=_source(f"{where}.{name}", option))
    profile = option.get("profile")
    if profile not in SURVEY_PROFILES:
        raise SpaceError(f"{where}.{name}.profile = {profile!r}: allowed is one of {', '.join(SURVEY_PROFILES)}")
    _unknown(f"{where}.{name}", option, ("profile", "source", "reason") + SURVEY_PROFILES[profile])
    ranges = {}
    for part in SURVEY_PROFILES[profile]:
        if part not in option:
            raise SpaceError(f"{where}.{name}.{part}: missing; a {profile} profile needs "
                             f"{', '.join(SURVEY_PROFILES[profile])}")
        unit, low, high = SURVEY_UNITS[part]

        def check(w, v, low=low, high=high, unit=unit, part=part):
            if not low <= v <= high:
                raise SpaceError(f"{w} = {v!r}: allowed is [{low:g}, {high:g}] {unit} ({part})")
        ranges[part] = _range(f"{where}.{name}.{part}", part, {"range": option[part], "reason": "profile"}, check)
    return dict(profile=profile, ranges=ranges, source=_source(f"{where}.{name}", option))


def _unknown(where: str, spec: dict, allowed) -> None:
    for key in spec:
        if key not in allowed:
            raise SpaceError(f"{where}.{key}: unknown key; allowed: {', '.join(allowed)}")


def _parameter_key(where: str, key) -> None:
    if key not in parameter_specs():
        raise SpaceError(f"{where}.{key}: unknown key; allowed are the parameters of the table "
                         f"(srs-sim params) and {', '.join(DERIVED)}")


def _draw(where: str, key, spec) -> Draw:
    if not isinstance(key, str) or (key not in DERIVED and key not in parameter_specs()):
        _parameter_key(where.rsplit(".", 1)[0], key)
    if not isinstance(spec, dict):
        raise SpaceError(f"{where} = {spec!r}: allowed is a mapping with range:, choices: or value: and a source")
    _unknown(where, spec, DRAW_KEYS)
    kinds = [k for k in ("range", "choices", "value") if k in spec]
    if len(kinds) != 1:
        raise SpaceError(f"{where}: allowed is exactly one of range:, choices:, value: (got {kinds or 'none'})")
    named = key in ("rod_design", "unit", "survey")
    if named and kinds[0] != "choices":
        raise SpaceError(f"{where}: allowed is choices: {{name: option}} for {key}")

    def check(w, v):
        if key in DERIVED:
            _check_derived(w, key, _number(w, v))
        else:
            _check_against_table(w, key, v)

    if kinds[0] == "range":
        return _range(where, key, spec, check)
    if kinds[0] == "value":
        check(f"{where}.value", spec["value"])
        return Draw(key, "value", value=spec["value"], source=_source(where, spec))
    choices = spec["choices"]
    if named:
        if not isinstance(choices, dict) or not choices:
            raise SpaceError(f"{where}.choices: allowed is a non-empty mapping name -> option")
        options = tuple(_named_option(f"{where}.choices", key, str(n), o) for n, o in choices.items())
        return Draw(key, "choices", options=options, names=tuple(str(n) for n in choices),
                    weights=_weights(where, spec, len(options)), source=_source(where, spec))
    if not isinstance(choices, list) or not choices:
        raise SpaceError(f"{where}.choices = {choices!r}: an empty choice; allowed is a non-empty list")
    for i, value in enumerate(choices):
        check(f"{where}.choices[{i}]", value)
    return Draw(key, "choices", options=tuple(choices), weights=_weights(where, spec, len(choices)),
                source=_source(where, spec))


def _draws(where: str, section) -> dict:
    if section is None:
        return {}
    if not isinstance(section, dict):
        raise SpaceError(f"{where} = {section!r}: allowed is a mapping of draws")
    return {key: _draw(f"{where}.{key}", key, spec) for key, spec in section.items()}


def _whole(where: str, value, low: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < low:
        raise SpaceError(f"{where} = {value!r}: allowed is a whole number >= {low}")
    return value


def parse_space(doc: Any, path: str = "SPACE.yaml") -> Space:
    """A checked :class:`Space` from the parsed YAML ``doc`` (``path`` names it in messages and resolves ``base``)."""
    if not isinstance(doc, dict):
        raise SpaceError(f"{path}: allowed is a mapping with the keys {', '.join(TOP_KEYS)}")
    _unknown(path, doc, TOP_KEYS)
    base = doc.get("base")
    if base is not None:
        if not isinstance(base, str):
            raise SpaceError(f"{path}: base = {base!r}: allowed is a params file name")
        base = os.path.join(os.path.dirname(os.path.abspath(path)), base)
        if not os.path.isfile(base):
            raise SpaceError(f"{path}: base = {doc['base']!r}: no such file {base}")
    strokes = doc.get("strokes", {"min": 3, "max": 30})
    if not isinstance(strokes, dict):
        raise SpaceError(f"{path}: strokes = {strokes!r}: allowed is {{min: N, max: M}}")
    _unknown(f"{path}: strokes", strokes, ("min", "max", "reason", "source"))
    low = _whole(f"{path}: strokes.min", strokes.get("min", 3), 2)
    high = _whole(f"{path}: strokes.max", strokes.get("max", 30), 2)
    if high < low:
        raise SpaceError(f"{path}: strokes = {strokes!r}: an inverted range; allowed is min <= max")
    fixed = {}
    for key, spec in (doc.get("fixed") or {}).items():
        draw = _draw(f"fixed.{key}", key, spec)
        if draw.kind != "value" or key in DERIVED:
            raise SpaceError(f"fixed.{key}: allowed is value: v of a table parameter")
        fixed[key] = draw.value
    classes_doc = doc.get("classes")
    if not isinstance(classes_doc, dict) or not classes_doc:
        raise SpaceError(f"{path}: classes: allowed is a non-empty mapping of class names "
                         f"({', '.join(CONDITIONS)}, or several joined by +)")
    classes = {}
    for name, spec in classes_doc.items():
        try:
            conditions = class_conditions(str(name))
        except ValueError as exc:
            raise SpaceError(f"classes.{name}: {exc}") from None
        spec = dict(spec or {})
        reason = spec.pop("reason", spec.pop("source", ""))
        strokes = spec.pop("strokes", None)
        if strokes is not None:
            strokes = _whole(f"classes.{name}.strokes", strokes, 1)
        if not isinstance(reason, str) or not reason.strip():
            raise SpaceError(f"classes.{name}: a reason: string is required (what causes it)")
        draws = _draws(f"classes.{name}", spec)
        missing = missing_draws(conditions, draws)
        if missing:
            raise SpaceError(f"classes.{name}: missing {', '.join(missing)}: allowed is a class that draws the "
                             "size of each of its conditions")
        classes[str(name)] = CardClass(str(name), conditions, draws, reason.strip(), strokes)
    return Space(path=path, base=base, min_strokes=low, max_strokes=high,
                 card_samples=_whole(f"{path}: card_samples", doc.get("card_samples", 200), 16),
                 samples_per_design=_whole(f"{path}: samples_per_design", doc.get("samples_per_design", 1), 1),
                 fixed=fixed, design=_draws("design", doc.get("design")),
                 condition=_draws("condition", doc.get("condition")), classes=classes)


def read_space(path: str) -> Space:
    """Read and check SPACE.yaml at ``path`` (SpaceError for a file that is missing, not YAML, or refused)."""
    try:
        with open(path, encoding="utf-8") as stream:
            doc = read_yaml(stream)  # as params files: 1.0e6 is a number
    except OSError as exc:
        raise SpaceError(f"{path}: {exc.strerror}") from None
    except yaml.YAMLError as exc:
        raise SpaceError(f"{path}: not YAML: {exc}") from None
    return parse_space(doc, path)
