"""Fuzzed ``ros2 param set`` (issue #26 point 4): every set is taken and the well steps on, or refused naming the key.

One short well node (the harness's) takes parameter sets of every table
name with values of every ROS parameter type (NaN and infinities, empty and
long arrays, strings where numbers belong) through its ``set_parameters``
service, as ``ros2 param set`` sends them. A set the node takes must leave
it stepping with finite states; a refused one must say why with the name in
the reason, keep the old value and keep the node stepping. Sets accumulate:
the well lives through all of them (derandomized, so a run is repeatable).
"""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from rcl_interfaces.srv import SetParameters
from rclpy.parameter import Parameter

from srs_sim.model.parameters.table import parameter_specs
from srs_sim.ros.common.ros_parameters import ros_type

from harness import Harness

NAMES = sorted(parameter_specs())
T = Parameter.Type
finite_or_not = st.one_of(st.floats(-1e4, 1e4), st.sampled_from([math.nan, math.inf, -math.inf, 0.0, 1e300]))
VALUES = {
    T.DOUBLE: finite_or_not,
    T.INTEGER: st.integers(-2**31, 2**31),
    T.BOOL: st.booleans(),
    T.STRING: st.one_of(st.text(max_size=10), st.sampled_from(["rk4", "unit", "ideal", "chamber", "/tmp/x"])),
    T.DOUBLE_ARRAY: st.lists(finite_or_not, max_size=5),
    T.INTEGER_ARRAY: st.lists(st.integers(-100, 100), max_size=3),
    T.BOOL_ARRAY: st.lists(st.booleans(), max_size=3),
    T.STRING_ARRAY: st.lists(st.text(max_size=6), max_size=3),
}


TAKEN = {True: 0, False: 0}  # sets taken and refused, for the test below
RUNTIME = sorted(name for name, spec in parameter_specs().items() if spec.runtime)


@st.composite
def parameter_set(draw):
    """Half the sets a run-time parameter of its declared type, its range's values mostly; the rest anything."""
    if draw(st.booleans()):
        name = draw(st.sampled_from(RUNTIME))
        spec = parameter_specs()[name]
        kind = ros_type(spec)
        if spec.choices:
            return Parameter(name, kind, draw(st.sampled_from(list(spec.choices))))
        if kind in (T.DOUBLE, T.DOUBLE_ARRAY) and spec.low is not None and spec.high is not None:
            inside = st.one_of(st.floats(spec.low, spec.high), finite_or_not)
            return Parameter(name, kind, draw(inside if kind == T.DOUBLE else st.lists(inside, min_size=1,
                                                                                     max_size=3)))
        return Parameter(name, kind, draw(VALUES[kind]))
    name = draw(st.sampled_from(NAMES))
    kind = draw(st.sampled_from(list(VALUES)))
    return Parameter(name, kind, draw(VALUES[kind]))


@pytest.fixture(scope="module")
def harness():
    with Harness() as h:
        h.add_short_well({"real_time_factor": 5.0})
        yield h


@settings(derandomize=True, database=None, deadline=None, max_examples=80,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(parameter_set())
def test_a_parameter_set_is_taken_and_the_well_steps_or_is_refused_naming_it(harness, param):
    well = harness.wells[0]
    before = well.get_parameter(param.name).value
    request = SetParameters.Request(parameters=[param.to_parameter_msg()])
    result, = harness.call(SetParameters, "srs_sim/set_parameters", request).results
    TAKEN[result.successful] += 1
    if not result.successful:
        assert param.name in result.reason, result.reason
        assert well.get_parameter(param.name).value == before
    t = well.sim.t
    assert harness.spin_until(lambda: well.sim.t > t + 0.02, 20.0), f"the well stopped stepping after {param}"
    assert np.all(np.isfinite(well.sim.x)), f"the state is not finite after {param}"


def test_the_fuzz_took_some_sets_and_refused_others():
    """Both branches above ran (the property test ran before this one, in file order)."""
    assert TAKEN[True] >= 10 and TAKEN[False] >= 10, TAKEN
