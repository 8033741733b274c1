"""The package's imports, read from the source: no cycle, no ROS in the ROS-free layers, the layers of
docs/architecture.md.

Every ``import`` and ``from ... import`` counts, at module level or inside a
function (a lazy import is still a dependency: it only moves the failure to
run time). Nothing is imported here, so the check also holds for code that
no test runs.
"""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "srs_sim"

# Top-level packages that are ROS: the client library, message/service/interface packages, the ament index.
ROS_EXACT = {"rclpy", "rcl_interfaces", "builtin_interfaces", "std_srvs", "ament_index_python"}
ROS_SUFFIXES = ("_msgs", "_srvs", "_interfaces")
ROS_PREFIXES = ("rosidl_", "rosbag2", "rcl")
ROS_FREE = ("model", "diagnostics", "analysis", "control", "field", "dataset")

# Layer -> the layers its modules may import (besides their own). docs/architecture.md, "Layers".
BASE = "base"  # srs_sim/__init__.py (the version), default_params.py, stop_signals.py: import nothing of srs_sim
ALLOWED = {
    BASE: set(),
    "model": {BASE},
    "diagnostics": {BASE, "model"},
    "analysis": {BASE, "model"},
    "control": {BASE, "model", "diagnostics"},
    "field": {BASE, "model"},
    "dataset": {BASE, "model", "diagnostics"},
    "bag": {BASE},
    "ros": {BASE},  # srs_sim/ros/__init__.py: the folder's docstring
    "ros.common": {BASE, "model", "control", "bag"},
    "ros.well": {BASE, "model", "diagnostics", "control", "field", "bag", "ros.common"},
    "ros.unit": {BASE, "model", "control", "ros.common"},
    "ros.poc": {BASE, "model", "diagnostics", "control", "ros.common"},
    "ros.replay": {BASE, "bag", "ros.common"},
    "bench": {BASE, "model", "analysis", "field", "ros.common", "ros.well"},
    "cli": {BASE, "model", "diagnostics", "analysis", "control", "field", "dataset", "bag", "ros.common", "ros.well", "ros.unit",
            "ros.poc", "ros.replay", "bench"},
}


# The model's rooms -> the rooms their modules may import (besides their own). docs/architecture.md, "The
# model's rooms". The only module at srs_sim/model/ itself is its __init__ (the package's docstring).
MODEL_ROOMS = {
    "parameters": set(),
    "time": {"parameters"},
    "rods": {"parameters", "time"},
    "pump": {"parameters", "time", "rods"},
    "drive": {"parameters", "time"},
    "well": {"parameters", "time", "rods", "pump", "drive"},
}


def package_modules() -> dict[str, Path]:
    """Dotted module name -> file, for every module of srs_sim (a package by its ``__init__``'s name)."""
    out = {}
    for path in PACKAGE.rglob("*.py"):
        parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
        name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        out[name] = path
    return out


MODULES = package_modules()


def layer_of(module: str) -> str:
    parts = module.split(".")[1:]
    if not parts or parts in (["default_params"], ["stop_signals"]):
        return BASE
    if parts[0] == "ros" and len(parts) > 1:
        return "ros." + parts[1]
    return parts[0]


def imported_names(module: str) -> list[tuple[str, int]]:
    """(dotted name as written, resolved against ``module`` for relative imports; line) of every import."""
    path = MODULES[module]
    is_package = path.name == "__init__.py"
    out = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            out += [(alias.name, node.lineno) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                anchor = module.split(".") if is_package else module.split(".")[:-1]
                anchor = anchor[:len(anchor) - (node.level - 1)]
                base = ".".join(anchor + ([node.module] if node.module else []))
            else:
                base = node.module or ""
            out += [(f"{base}.{alias.name}", node.lineno) for alias in node.names] + [(base, node.lineno)]
    return out


def package_edges() -> dict[str, set[str]]:
    """Module -> the srs_sim modules it imports (the longest existing prefix of each imported name)."""
    edges = {m: set() for m in MODULES}
    for module in MODULES:
        for name, _ in imported_names(module):
            while name and name not in MODULES:
                name = name.rpartition(".")[0]
            if name and name != module and not module.startswith(name + "."):  # its own packages: always loaded
                edges[module].add(name)
    return edges


def cycles(edges: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan), each sorted."""
    index, low, stack, on_stack, found, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in edges[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in sorted(edges):
        if v not in index:
            visit(v)
    return found


def is_ros(name: str) -> bool:
    top = name.split(".")[0]
    return top in ROS_EXACT or top.endswith(ROS_SUFFIXES) or top.startswith(ROS_PREFIXES)


def test_the_walk_sees_the_packages_modules_and_their_imports():
    # The checks below only mean something if the walk finds the code: the known modules and a known edge.
    assert {"srs_sim.model.well.simulation", "srs_sim.control.pacing", "srs_sim.ros.well.well_node",
            "srs_sim.cli.main"} <= set(MODULES)
    edges = package_edges()
    assert "srs_sim.model.well.simulation" in edges["srs_sim.ros.well.well_node"]
    assert "srs_sim.ros.well.well_node" in edges["srs_sim.cli.main"]  # a lazy import, inside cmd_run
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert is_ros("rclpy.node") and is_ros("sensor_msgs.msg") and is_ros("std_srvs.srv")
    assert is_ros("rosidl_parser.definition") and not is_ros("numpy") and not is_ros("mcap")


def test_no_import_cycle_anywhere():
    assert cycles(package_edges()) == []


@pytest.mark.parametrize("layer", ROS_FREE)
def test_the_ros_free_layers_import_no_ros(layer):
    found = [f"{MODULES[m].relative_to(PACKAGE.parent)}:{line}: {name}"
             for m in MODULES if layer_of(m) == layer
             for name, line in imported_names(m) if is_ros(name)]
    assert found == []


def test_every_module_imports_only_the_layers_below_it():
    assert {layer_of(m) for m in MODULES} <= set(ALLOWED), "a new folder: give it a layer here and in the docs"
    wrong = []
    for module, targets in package_edges().items():
        here = layer_of(module)
        for target in targets:
            there = layer_of(target)
            if there != here and there not in ALLOWED[here]:
                wrong.append(f"{module} ({here}) imports {target} ({there})")
    assert wrong == []


def test_nothing_imports_the_command_line():
    users = sorted(m for m, targets in package_edges().items()
                   if layer_of(m) != "cli" and any(layer_of(t) == "cli" for t in targets))
    assert users == []


def room_of(module: str) -> str | None:
    """The model room of a module of srs_sim.model (``srs_sim.model.pump.ball_valve`` -> ``pump``)."""
    parts = module.split(".")
    return parts[2] if len(parts) > 2 and parts[:2] == ["srs_sim", "model"] else None


def test_every_model_module_lives_in_a_room():
    model = [m for m in MODULES if layer_of(m) == "model"]
    assert len(model) > 30
    loose = [m for m in model if m != "srs_sim.model" and room_of(m) not in MODEL_ROOMS]
    assert loose == [], "a module of model/ outside the rooms: give it one here and in docs/architecture.md"


def test_every_model_room_imports_only_the_rooms_its_rule_allows():
    assert room_of("srs_sim.model.drive.surface_unit.unit_drive") == "drive"
    wrong = []
    for module, targets in package_edges().items():
        here = room_of(module)
        if here is None:
            continue
        for target in targets:
            there = room_of(target)
            if there is not None and there != here and there not in MODEL_ROOMS[here]:
                wrong.append(f"{module} ({here}) imports {target} ({there})")
    assert wrong == []
