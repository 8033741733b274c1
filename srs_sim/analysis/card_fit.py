"""Fit the model to a measured surface card: ``srs-sim fit``.

The unknowns are physical parameters of the table (by default
``rod_damping.damping_factor`` and ``well.dynamic_fluid_level``) and the load
cell's gain and zero offset, which the fit reports but never puts into the
physics: the prediction of a measured load is ``gain * F_model + offset``.
The residual is the measured minus the predicted upstroke and downstroke
loads on one position grid (``card_compare.branch_loads``, the card's own
stroke), in units of the measured load range; ``scipy.optimize.least_squares``
(trust-region reflective, within the table's ranges) minimises it from the
a-priori values (the params file's, gain 1, offset 0).

Every candidate is the model's periodic steady state (``steady_cards``,
warm-started from the nearest steady state already run). The Jacobian's
columns of the physical parameters are forward differences, those of gain and
offset exact (the prediction is linear in them). The candidates of one
Jacobian run one after the other, not as one ``SimulationBatch``: a batch
lets its wells differ only in the unit's set point and, with a chamber pump,
the level (``simulation_batch.PER_WELL_CHAMBER``), and the damping factor
sets the string's retardation time, one per batch (``batch_key``), so the
damping's candidate could not share a batch with the others; with two
physical parameters that leaves nothing to batch.

The result is the fitted well as FITTED.yaml holds it (the values rounded
to its digits) run once more from its initial state, as a node started on
that file runs it: its card at the stroke it settles (``fitted_stroke``) is
the fit's physical card, point for point what the node publishes as that
stroke, and its residual is the one reported.

The 1-sigma of each unknown is from the Jacobian at the optimum and the
residual variance, s^2 (J^T J)^-1 with s^2 = |r|^2 / (m - p); parameters the
card cannot tell apart (a near-singular J^T J, or a correlation above
``CORRELATED``) are reported with their correlation.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from srs_sim.model.parameters.parameter_declaration import ParameterError
from srs_sim.model.parameters.table import WellParameters, parameter_specs
from srs_sim.model.rods.survey import survey_of
from srs_sim.model.well.simulation_batch import OUTSIDE_THE_STEP

from .card_compare import branch_loads, grid_points, position_grid
from .card_file import STROKE_TOLERANCE, MeasuredCard
from .fitted_params import format_value
from .steady_cards import NotSteady, SteadyCards, cold_steady_card

DEFAULT_FIT = ("rod_damping.damping_factor", "well.dynamic_fluid_level")
GAIN, OFFSET = "load_cell.gain", "load_cell.offset"
# Parameters that change the state's layout (elements, nodes, pump or drive): a candidate could not start from
# another's steady state, and the card would come from another discretisation, not another well.
LAYOUT = frozenset(("rod_string.element_length", "rod_string.section_lengths", "well.pump_depth",
                    "rod_string.initial_state", "absorber.enabled", "pump.model", "drive.mode",
                    "survey.measured_depths", "survey.inclinations", "survey.azimuths"))
DIFFERENCE_STEP = 0.02  # forward-difference step, relative to a parameter's scale
CORRELATED = 0.95  # |correlation| above which two unknowns are reported as hard to tell apart
SINGULAR = 1e8  # condition number of the column-scaled J^T J above which it is near-singular
MAX_RESIDUAL = 0.10  # residual RMS at the optimum above this fraction of the range: the card does not fit
GAIN_BOUNDS = (0.5, 1.5)
OFFSET_BOUNDS = 0.5  # +- this fraction of the measured load range


class FitError(ValueError):
    """A fit that cannot be made or a card that does not fit: the message names what disagrees."""


@dataclass
class Unknown:
    """One scalar unknown: a parameter (or one entry of a list parameter) or a load-cell constant."""

    name: str  # dotted name, ``name[i]`` for a list entry, or GAIN / OFFSET
    unit: str
    a_priori: float
    low: float
    high: float
    scale: float  # the fit works in value / scale
    physical: bool
    fitted: float = math.nan
    sigma: float = math.nan
    bound_hit: str = ""


@dataclass
class FitResult:
    unknowns: list
    rms_a_priori: float  # residual RMS, fraction of the measured range
    rms_fitted: float
    correlations: list  # (name, name, correlation) above CORRELATED
    singular: bool
    condition: float
    evaluations: int
    strokes: int
    seconds: float
    iterations: int
    message: str
    fitted_values: dict = field(default_factory=dict)  # dotted name -> value for the params file
    measured_range: float = math.nan
    a_priori_card: tuple = ()
    fitted_card: tuple = ()  # physical model card (position above the bottom, load), before gain and offset
    fitted_stroke: int = 0  # the stroke that card is of, run from the initial state (a node's stroke number)
    fitted_surface: np.ndarray | None = None  # that stroke's (samples, 2) polished-rod position [m], load [N]

    def as_dict(self) -> dict:
        return {"unknowns": [u.__dict__ for u in self.unknowns], "rms_a_priori_percent": self.rms_a_priori * 100,
                "rms_fitted_percent": self.rms_fitted * 100, "correlations": self.correlations,
                "singular": self.singular, "condition": self.condition, "evaluations": self.evaluations,
                "strokes": self.strokes, "seconds": self.seconds, "iterations": self.iterations,
                "message": self.message, "fitted_values": self.fitted_values, "measured_range": self.measured_range,
                "fitted_stroke": self.fitted_stroke}


def uncertainty(J: np.ndarray, r: np.ndarray, names) -> tuple[np.ndarray, list, float]:
    """1-sigma of each unknown, the pairs correlated above ``CORRELATED``, and the condition number of J^T J.

    The covariance is s^2 (J^T J)^-1, s^2 = |r|^2 / (m - p), computed on the
    column-scaled J (each column of unit norm) so that the condition number
    measures how well the card tells the unknowns apart, not their units
    (a pseudo-inverse: a singular J^T J gives finite, meaningless sigmas, and
    the condition number says so).

    Returns
    -------
    (sigma (p,), [(name, name, correlation)], condition)
    """
    m, p = J.shape
    norms = np.linalg.norm(J, axis=0)
    norms[norms == 0] = 1.0
    scaled = J / norms
    jtj = scaled.T @ scaled
    eigen = np.linalg.eigvalsh(jtj)
    condition = float(eigen[-1] / eigen[0]) if eigen[0] > 0 else math.inf
    variance = float(r @ r) / max(m - p, 1)
    covariance = np.linalg.pinv(jtj) * variance / np.outer(norms, norms)
    sigma = np.sqrt(np.maximum(np.diag(covariance), 0.0))
    safe = np.where(sigma > 0, sigma, 1.0)
    correlation = covariance / np.outer(safe, safe)
    correlated = [(names[i], names[j], float(correlation[i, j]))
                  for i in range(p) for j in range(i + 1, p) if abs(correlation[i, j]) > CORRELATED]
    return sigma, correlated, condition


def fit_unknowns(params: WellParameters, names) -> list[Unknown]:
    """The scalar unknowns of the parameters ``names`` (each entry of a list parameter its own), then gain, offset.

    Raises
    ------
    FitError
        A name that is not a parameter, not numeric, outside the model's
        step, a numerics setting, or one that changes the model's layout.
    """
    specs = parameter_specs()
    unknowns = []
    for name in dict.fromkeys(names):
        spec = specs.get(name)
        if spec is None:
            raise FitError(f"--fit {name}: not a parameter of the table")
        if spec.kind not in (float, tuple) or spec.low is None or spec.high is None:
            raise FitError(f"--fit {name}: not a numeric parameter ({spec.allowed()})")
        if name in LAYOUT:
            raise FitError(f"--fit {name}: changes the model's layout (elements, pump or drive), not a property of "
                           "the well the card can tell")
        if name in OUTSIDE_THE_STEP or name.startswith("numerics.") or name.startswith("record."):
            raise FitError(f"--fit {name}: does not enter the model's physics (nothing of the card depends on it)")
        value = params.get(name)
        entries = list(enumerate(value)) if spec.kind is tuple else [(None, value)]
        if not entries:
            raise FitError(f"--fit {name}: the list is empty in the params file: nothing to fit")
        for i, v in entries:
            low = spec.low + (1e-9 * max(1.0, abs(spec.low)) if spec.low_open else 0.0)
            high = spec.high
            if name == "well.dynamic_fluid_level":
                high = min(high, pump_tvd(params))  # the level is a TVD: at most the pump's (survey_of refuses more)
            scale = abs(v) if v != 0.0 else 0.1 * (high - low)
            if not math.isfinite(scale) or scale <= 0.0:
                scale = 1.0
            unknowns.append(Unknown(name if i is None else f"{name}[{i}]", spec.unit, float(v), low, high, scale,
                                    True))
    return unknowns


def pump_tvd(params: WellParameters) -> float:
    """True vertical depth of the pump [m]: its measured depth in a vertical well, the survey's TVD otherwise."""
    path = survey_of(params.with_values({"well.dynamic_fluid_level": 0.0}))
    return float(params.well.pump_depth) if path is None else float(path.tvd(params.well.pump_depth))


def as_written(values: dict) -> dict:
    """The fitted values as FITTED.yaml holds them (``format_value``'s digits): what a node started on it reads."""
    return {k: (tuple(float(format_value(x)) for x in v) if isinstance(v, tuple) else float(format_value(v)))
            for k, v in values.items()}


def _values(unknowns, z) -> dict:
    """Dotted name -> value of the physical unknowns at the scaled point z (list entries gathered)."""
    values: dict = {}
    for u, zi in zip(unknowns, z):
        if not u.physical:
            continue
        value = float(zi) * u.scale
        if u.name.endswith("]"):
            base, index = u.name[:-1].split("[")
            values.setdefault(base, {})[int(index)] = value
        else:
            values[u.name] = value
    return {k: (tuple(v[i] for i in sorted(v)) if isinstance(v, dict) else v) for k, v in values.items()}


def fit_card(params: WellParameters, card: MeasuredCard, names=DEFAULT_FIT, progress=None,
             tolerance: float = 1e-4, max_evaluations: int = 60) -> FitResult:
    """Fit the physical parameters ``names`` and the load cell's gain and offset to ``card``.

    Parameters
    ----------
    params : WellParameters
        The a-priori well (its ``drive.spm`` the card's, ``read_card`` checks).
    card : MeasuredCard
    names : sequence of str
        Dotted parameter names to fit (``fit_unknowns``).
    progress : callable, optional
        Called with one line per iteration.
    tolerance : float
        Steady-state tolerance of every candidate (``steady_cards``).
    max_evaluations : int
        Residual evaluations of least_squares at most.

    Raises
    ------
    FitError
        Bad names, a stroke off the unit's by more than 5 %, a candidate
        that does not settle, a residual above 10 % of the range at the optimum.
    """
    from scipy.optimize import least_squares

    started = time.perf_counter()
    model_stroke = params.drive.stroke_length
    if abs(card.stroke - model_stroke) > STROKE_TOLERANCE * model_stroke:
        raise FitError(f"{card.source}: the card's stroke {card.stroke:.4g} m differs from drive.stroke_length = "
                       f"{model_stroke:.4g} m by more than {STROKE_TOLERANCE * 100:.0f} %")
    physical = fit_unknowns(params, names)
    load_range = card.load_range
    unknowns = physical + [Unknown(GAIN, "", 1.0, *GAIN_BOUNDS, 1.0, False),
                           Unknown(OFFSET, "N", 0.0, -OFFSET_BOUNDS * load_range, OFFSET_BOUNDS * load_range,
                                   load_range, False)]
    grid = position_grid(card.stroke, grid_points(len(card.load)))
    measured = branch_loads(card.position, card.load, grid)
    cards = SteadyCards(params, {u.name.split("[")[0]: u.scale for u in physical}, tolerance=tolerance)
    cache: dict[tuple, tuple] = {}  # scaled physical point -> (ModelCard, its loads on the grid)
    count = len(physical)

    def model(zp) -> tuple:
        key = tuple(float(v) for v in zp)
        if key not in cache:
            try:
                card_ = cards.card(_values(physical, zp))
            except ParameterError as exc:
                raise FitError(f"a candidate of the fit is refused by the table: {exc}") from None
            except NotSteady as exc:
                raise FitError(str(exc)) from None
            cache[key] = (card_, branch_loads(card_.position, card_.load, grid))
        return cache[key]

    def model_loads(zp) -> np.ndarray:
        return model(zp)[1]

    def residual(z) -> np.ndarray:
        gain, offset = z[count], z[count + 1] * load_range
        return (measured - (gain * model_loads(z[:count]) + offset)) / load_range

    iterations = 0

    def jacobian(z, report: bool = True) -> np.ndarray:
        nonlocal iterations
        iterations += report
        base = model_loads(z[:count])
        gain = z[count]
        columns = []
        for i, u in enumerate(physical):
            step = DIFFERENCE_STEP * (1.0 if z[i] * u.scale + DIFFERENCE_STEP * u.scale <= u.high else -1.0)
            zi = np.array(z[:count], dtype=float)
            zi[i] += step
            columns.append(-gain * (model_loads(zi) - base) / step / load_range)
        columns.append(-base / load_range)
        columns.append(-np.ones_like(base))
        if progress is not None and report:
            rms = float(np.sqrt(np.mean(residual(z) ** 2)))
            shown = ", ".join(f"{u.name} {zk * u.scale:.6g}" for u, zk in zip(unknowns, z))
            progress(f"iteration {iterations}: residual RMS {rms * 100:.3f} % of range; {shown}; "
                     f"{cards.evaluations} model cards, {time.perf_counter() - started:.0f} s")
        return np.column_stack(columns)

    z0 = np.array([u.a_priori / u.scale for u in unknowns])
    lower = np.array([u.low / u.scale for u in unknowns])
    upper = np.array([u.high / u.scale for u in unknowns])
    z0 = np.clip(z0, lower, upper)
    rms0 = float(np.sqrt(np.mean(residual(z0) ** 2)))
    a_priori_card = model(z0[:count])[0]
    solution = least_squares(residual, z0, jac=jacobian, bounds=(lower, upper), method="trf", x_scale=1.0,
                             xtol=1e-4, ftol=1e-6, gtol=1e-8, max_nfev=max_evaluations)
    z = solution.x
    r = residual(z)
    rms = float(np.sqrt(np.mean(r ** 2)))
    J = jacobian(z, report=False)
    sigma, correlated, condition = uncertainty(J, r, [u.name for u in unknowns])
    for i, u in enumerate(unknowns):
        u.fitted = float(z[i] * u.scale)
        u.sigma = float(sigma[i] * u.scale)
        if solution.active_mask[i] != 0 or np.isclose(z[i], lower[i], rtol=0, atol=1e-9) or \
                np.isclose(z[i], upper[i], rtol=0, atol=1e-9):
            u.bound_hit = "low" if abs(z[i] - lower[i]) <= abs(z[i] - upper[i]) else "high"
    # The fitted well as FITTED.yaml will hold it, run from its initial state as a node runs it: its card
    # (not the warm-started candidate's, which differs by less than the steady tolerance) is the fit's result,
    # and its residual the one reported.
    fitted_values = as_written(_values(physical, z[:count]))
    try:
        fitted_card = cold_steady_card(params.with_values(fitted_values), tolerance=tolerance)
    except NotSteady as exc:
        raise FitError(f"the fitted well: {exc}") from None
    r = (measured - (z[count] * branch_loads(fitted_card.position, fitted_card.load, grid)
                     + z[count + 1] * load_range)) / load_range
    rms = float(np.sqrt(np.mean(r ** 2)))
    result = FitResult(unknowns, rms0, rms, correlated, condition > SINGULAR, condition, cards.evaluations,
                       cards.strokes, time.perf_counter() - started, iterations, solution.message, fitted_values,
                       load_range, (a_priori_card.position, a_priori_card.load),
                       (fitted_card.position, fitted_card.load), fitted_card.number, fitted_card.surface)
    if rms > MAX_RESIDUAL:
        worst = int(np.argmax(np.abs(r)))
        branch = "upstroke" if worst < len(grid) else "downstroke"
        raise FitError(f"{card.source}: the card does not fit: residual RMS {rms * 100:.1f} % of the load range at "
                       f"the optimum (allowed {MAX_RESIDUAL * 100:.0f} %), worst on the {branch} at "
                       f"{grid[worst % len(grid)]:.2f} m ({r[worst] * 100:+.1f} %)")
    return result


def format_fit(result: FitResult) -> str:
    """The table of the fit: a-priori, fitted, 1-sigma, bound hit; residuals; correlations."""
    lines = [f"{'parameter':34s}{'unit':>8s}{'a priori':>14s}{'fitted':>14s}{'1-sigma':>12s}  bound"]
    for u in result.unknowns:
        lines.append(f"{u.name:34s}{u.unit:>8s}{u.a_priori:14.6g}{u.fitted:14.6g}{u.sigma:12.3g}  "
                     f"{u.bound_hit or '-'}")
    offset = next(u for u in result.unknowns if u.name == OFFSET)
    lines.append(f"load-cell offset {offset.fitted / result.measured_range * 100:+.3f} % of the measured range "
                 "(gain and offset are the load cell's: reported, not applied to the physics)")
    lines.append(f"residual RMS: a priori {result.rms_a_priori * 100:.3f} %, fitted {result.rms_fitted * 100:.3f} % "
                 "of the measured load range")
    if result.singular:
        lines.append(f"near-singular Jacobian (condition number {result.condition:.3g}): the card cannot tell "
                     "some of these parameters apart; their 1-sigma values are not to be trusted")
    for a, b, c in result.correlations:
        lines.append(f"correlated: {a} and {b}, correlation {c:+.3f}")
    lines.append(f"{result.iterations} iterations, {result.evaluations} model cards ({result.strokes} strokes), "
                 f"{result.seconds:.1f} s; {result.message}")
    return "\n".join(lines)
