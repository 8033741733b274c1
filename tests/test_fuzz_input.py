"""Fuzzed input (issue #26 point 4): every value is taken, and a model built from it steps, or refused naming the key.

Property tests (hypothesis, derandomized so a run is repeatable) over the
ways a value reaches the model: a dotted override (what ``--set`` and a
params file's entries become), the params-file reader on arbitrary YAML
text, a FIELD.yaml document, and the command line's ``--set``. A value the
table takes must give a model that steps 1,000 steps with finite states; a
value it refuses must be refused with a ParameterError (one line for the
command line, exit 2) whose message names the key. Anything else (another
exception, a traceback) fails the test.
"""

import contextlib
import io
import math
import re

import numpy as np
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from srs_sim.cli.main import main
from srs_sim.field.field_file import field_from_document
from srs_sim.model.parameters.parameter_declaration import ParameterError
from srs_sim.model.parameters.table import load_parameters, parameter_specs
from srs_sim.model.well.simulation import Simulation

from harness import CONFIG

SPECS = parameter_specs()
NAMES = sorted(SPECS)
COARSE = {"rod_string.element_length": 25.0}  # 80 elements: 1,000 steps in a fraction of a second
STEPS = 1000
FUZZ = settings(derandomize=True, database=None, deadline=None, max_examples=150,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])

anything = st.one_of(st.none(), st.booleans(), st.integers(-10**12, 10**12),
                     st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=12),
                     st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=4),
                     st.dictionaries(st.text(max_size=5), st.integers(), max_size=2))


@st.composite
def near_the_range(draw, name):
    """A value of the parameter's own kind, mostly inside its range, often just outside it or non-finite."""
    spec = SPECS[name]
    if spec.choices:
        return draw(st.one_of(st.sampled_from(list(spec.choices)), st.text(max_size=8)))
    if spec.kind is bool:
        return draw(st.booleans())
    low = spec.low if spec.low is not None else -1e6
    high = spec.high if spec.high is not None else 1e6
    span = max(high - low, 1e-9)
    inside = st.floats(low, high)
    number = st.one_of(inside, inside, inside, st.floats(low - 0.1 * span, high + 0.1 * span),
                       st.sampled_from([low, high, math.nan, math.inf, -math.inf, 0.0]))
    if spec.kind is tuple:
        return draw(st.lists(number, min_size=1, max_size=3))
    return draw(number)


@st.composite
def override(draw):
    name = draw(st.sampled_from(NAMES))
    return name, draw(near_the_range(name) if draw(st.integers(0, 3)) else anything)


def steps_finitely(params) -> None:
    sim = Simulation(params)
    for _ in range(STEPS):
        row = sim.step()
    assert np.all(np.isfinite(sim.x)), "the state is not finite after 1,000 steps"
    assert np.all(np.isfinite(row[..., :3])), "the first logged columns are not finite"


def taken_or_named(name: str, make) -> None:
    """``make()`` gives parameters that step finitely, or raises a ParameterError naming ``name``."""
    try:
        params = make()
        steps_finitely(params)
    except ParameterError as exc:
        assert name in str(exc), f"the refusal does not name {name}: {exc}"


@settings(FUZZ, max_examples=300)
@given(override())
def test_an_override_is_taken_and_steps_or_is_refused_naming_its_key(item):
    name, value = item
    taken_or_named(name, lambda: load_parameters(str(CONFIG), {**COARSE, name: value}))


@FUZZ
@given(st.dictionaries(st.sampled_from(NAMES + ["no_such.key", "well"]), anything, min_size=1, max_size=3))
def test_a_params_file_of_any_values_loads_or_is_refused(tmp_path_factory, values):
    """A params file with arbitrary values under ros__parameters: a ParameterError names one of its keys."""
    nested: dict = {}
    for dotted, value in values.items():
        group, _, key = dotted.rpartition(".")
        (nested.setdefault(group, {}) if group else nested)[key] = value
    path = tmp_path_factory.mktemp("fuzz") / "params.yaml"
    path.write_text(yaml.safe_dump({"/**": {"ros__parameters": {**{"rod_string": {"element_length": 25.0}},
                                                               **nested}}}))
    try:
        params = load_parameters(str(path))
    except ParameterError as exc:
        assert any(name.rpartition(".")[2] in str(exc) for name in values), str(exc)
        return
    steps_finitely(params)


@FUZZ
@given(st.text(max_size=200))
def test_a_params_file_of_any_text_loads_or_is_refused_naming_the_file(tmp_path_factory, text):
    path = tmp_path_factory.mktemp("fuzz") / "params.yaml"
    path.write_text(text)
    try:
        load_parameters(str(path))
    except ParameterError as exc:
        # A file that is not a params file names the file; a value the table refuses names its key.
        assert str(path) in str(exc) or re.match(r"[a-z_]+\.[a-z_]+ = ", str(exc)), str(exc)


@FUZZ
@given(st.one_of(anything, st.dictionaries(st.sampled_from(["field", "wells", "name", "overrides", "x"]),
                                           anything, max_size=3),
                 st.fixed_dictionaries({"wells": st.lists(st.dictionaries(
                     st.sampled_from(["namespace", "params", "overrides", "bag"]),
                     st.one_of(anything, st.sampled_from(["/a/w1", str(CONFIG), "w"])), max_size=3), max_size=2)})))
def test_a_field_document_is_read_or_refused(doc):
    try:
        field_from_document(doc, "FIELD.yaml", str(CONFIG.parent))
    except ParameterError as exc:
        assert str(exc).startswith("FIELD.yaml: ") and "\n" not in str(exc), str(exc)  # the file, one line


@settings(derandomize=True, database=None, deadline=None, max_examples=40,
          suppress_health_check=[HealthCheck.too_slow])
@given(override(), st.sampled_from(["yaml", "text"]))
def test_the_command_lines_set_is_taken_or_refused_in_one_line(item, form):
    name, value = item
    text = yaml.safe_dump(value, default_flow_style=True).strip().removesuffix("...").strip() \
        if form == "yaml" else str(value)
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        status = main(["simulate", "--params", str(CONFIG), "--set", "rod_string.element_length=25",
                       "--set", f"{name}={text}", "--duration", "0.2"])
    message = err.getvalue()
    assert "Traceback" not in message, message
    assert status in (0, 2), message
    if status == 2:
        assert message.count("\n") == 1 and name in message, message


def test_a_viscous_crude_sets_the_step_by_the_plungers_fluid_friction():
    """What the override fuzz found: K = 30 Pa*s (a heavy crude, within the table's 0-100) diverged within 50 steps.

    The plunger's Newtonian fluid friction is lambda_pl = L_p * 2*pi*K / ln(r_b/r_p) (Eq. 17, Couette in the
    clearance) on the bottom node; RK4 is stable on the real axis for h * lambda_pl/m <= 2.785, so the step must
    keep h * lambda_pl/m within that, and the run stays finite.
    """
    params = load_parameters(str(CONFIG), {"fluid.consistency": 30.0})
    pump = params.pump
    r_p = pump.plunger_diameter / 2.0
    lambda_pl = pump.plunger_length * 2.0 * math.pi * 30.0 / math.log((r_p + pump.clearance) / r_p)
    sim = Simulation(params)
    rate = lambda_pl / sim.dynamics.geometry.node_mass[-1]
    assert sim.h * rate <= 2.785 and rate > 1e3  # the plunger's rate, not the string's frequency, sets the step
    for _ in range(2 * STEPS):
        sim.step()
    assert np.all(np.isfinite(sim.x))
