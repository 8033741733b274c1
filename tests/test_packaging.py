"""A real ROS 2 package: every import declared in package.xml, setup.py as ROS Python packages have it, the
pip set of the Makefile the same as package.xml's, pinned, and a colcon build that installs what ros2 run and
ros2 launch look for.

The imports are read from the source (tests/test_import_layers.py's walk):
a module the running code imports and package.xml does not declare is the
ImportError of a workspace set up with rosdep.
"""

import ast
import os
import re
import shutil
import stat
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from test_import_layers import MODULES, imported_names

ROOT = Path(__file__).resolve().parents[1]
PACKAGE_XML = ROOT / "package.xml"
# Python modules by their rosdep key (ros/rosdistro rosdep/python.yaml); a ROS package's module is its name.
ROSDEP_KEYS = {"numpy": "python3-numpy", "scipy": "python3-scipy", "numba": "python3-numba", "yaml": "python3-yaml",
               "matplotlib": "python3-matplotlib", "mcap_ros2": "mcap-ros2-support", "pytest": "python3-pytest",
               "pyarrow": "python3-pyarrow"}
# rosdep key -> PyPI name, for the keys whose pip package the Makefile installs.
PYPI_NAMES = {"python3-numpy": "numpy", "python3-scipy": "scipy", "python3-numba": "numba", "python3-yaml": "pyyaml",
              "python3-matplotlib": "matplotlib", "mcap-ros2-support": "mcap-ros2-support",
              "python3-pytest": "pytest", "python3-hypothesis": "hypothesis", "python3-pyarrow": "pyarrow"}
EXECUTABLES = ("well_node", "unit_node", "poc_node")


def depends(kind: str) -> set[str]:
    return {e.text.strip() for e in ET.parse(PACKAGE_XML).getroot().iter(kind)}


def keyless() -> dict[str, str]:
    """Module -> PyPI name of the dependencies package.xml names in a comment: ``(PyPI "x", imported as y)``."""
    text = PACKAGE_XML.read_text(encoding="utf-8")
    return {module: pypi for pypi, module in re.findall(r'\(PyPI "([\w.-]+)", imported as (\w+)', text)}


def third_party_imports() -> dict[str, str]:
    """Top-level module -> a module of srs_sim importing it, for every import that is neither stdlib nor srs_sim."""
    found = {}
    for module in MODULES:
        for name, _ in imported_names(module):
            top = name.split(".")[0]
            if top and top not in sys.stdlib_module_names and top not in ("srs_sim", "__future__"):
                found.setdefault(top, module)
    return found


def requirement_names(path: Path) -> set[str]:
    names = set()
    for line in path.read_text(encoding="utf-8").splitlines():
        line = line.split("#")[0].strip()
        if line and not line.startswith("-"):
            names.add(re.split(r"[\[<>=!~ ]", line)[0].lower())
    return names


def test_every_module_the_running_code_imports_is_declared_in_package_xml():
    imports = third_party_imports()
    assert {"numpy", "numba", "rclpy", "mcap", "sensor_msgs"} <= set(imports)  # the walk sees the imports
    declared, unkeyed = depends("exec_depend"), keyless()
    missing = [f"{top} (imported by {module})" for top, module in sorted(imports.items())
               if ROSDEP_KEYS.get(top, top) not in declared and top not in unkeyed]
    assert missing == []


def test_every_declared_run_time_dependency_is_used():
    used = {ROSDEP_KEYS.get(top, top) for top in third_party_imports()}
    launch = {name.split(".")[0] for path in (ROOT / "launch").glob("*.launch.py")
              for node in ast.walk(ast.parse(path.read_text(encoding="utf-8")))
              if isinstance(node, (ast.Import, ast.ImportFrom))
              for name in ([a.name for a in node.names] if isinstance(node, ast.Import) else [node.module])}
    assert {"launch", "launch_ros"} <= launch
    used |= launch | {"ros2launch"}  # the ros2 launch command itself
    assert sorted(depends("exec_depend") - used) == []


def test_keys_without_a_rosdep_entry_say_so_and_name_their_pip_package():
    # rosdistro's rosdep/python.yaml has neither python3-mcap nor python3-zstandard (checked 2026-12-18).
    assert keyless() == {"mcap": "mcap", "zstandard": "zstandard"}
    for module in keyless():
        assert f"pip install {module}" in PACKAGE_XML.read_text(encoding="utf-8")


def test_the_makefile_installs_package_xmls_set_pinned_by_the_constraints():
    runtime = requirement_names(ROOT / "requirements.txt")
    wanted = {PYPI_NAMES[key] for key in depends("exec_depend") if key in PYPI_NAMES} | set(keyless().values())
    assert wanted <= runtime
    assert {"ros-jazzy-rclpy", "ros-jazzy-common-interfaces"} <= runtime  # the ROS packages, from PyPI
    dev = requirement_names(ROOT / "requirements-dev.txt")
    assert {PYPI_NAMES[key] for key in depends("test_depend")} <= dev
    assert "-r requirements.txt" in (ROOT / "requirements-dev.txt").read_text(encoding="utf-8")
    pins = {}
    for line in (ROOT / "constraints.txt").read_text(encoding="utf-8").splitlines():
        if line.strip() and not line.startswith("#"):
            name, _, version = line.partition("==")
            assert version, f"constraints.txt: {line!r} is not pinned with =="
            pins[name.strip().lower().replace("_", "-")] = version
    unpinned = sorted(n for n in (runtime | dev) if n.replace("_", "-") not in pins)
    assert unpinned == []
    makefile = (ROOT / "Makefile").read_text(encoding="utf-8")
    assert "-c constraints.txt -r requirements-dev.txt" in makefile and "upgrade-deps:" in makefile
    assert "make test" in (ROOT / ".ci" / "run").read_text(encoding="utf-8")


def setup_call() -> dict:
    """The keyword arguments of setup.py's setup() call, as source text or literals."""
    tree = ast.parse((ROOT / "setup.py").read_text(encoding="utf-8"))
    call = next(n for n in ast.walk(tree) if isinstance(n, ast.Call) and getattr(n.func, "id", "") == "setup")
    return {k.arg: k.value for k in call.keywords}


def console_scripts() -> dict[str, str]:
    """Name -> entry point of setup.py's console scripts."""
    entries = ast.literal_eval(setup_call()["entry_points"])["console_scripts"]
    return dict(tuple(part.strip() for part in entry.split("=")) for entry in entries)


def test_setup_py_follows_the_ros_python_package_convention():
    kwargs = setup_call()
    assert ast.literal_eval(kwargs["install_requires"]) == ["setuptools"]  # the rest is package.xml's
    data_files = ast.unparse(kwargs["data_files"])
    for piece in ("('share/ament_index/resource_index/packages', ['resource/' + package_name])",
                  "('share/' + package_name, ['package.xml'])",
                  "('share/' + package_name + '/config', glob('config/*.yaml'))",
                  "('share/' + package_name + '/launch', glob('launch/*.launch.py'))"):
        assert piece in data_files, piece  # ast.unparse's spelling
    assert set(EXECUTABLES) | {"srs-sim"} <= set(console_scripts())
    assert "install_scripts=$base/lib/srs_sim" in (ROOT / "setup.cfg").read_text(encoding="utf-8")


def test_the_console_scripts_point_at_the_light_mains_that_install_the_stop_handlers_first():
    for name, target in console_scripts().items():
        module, _, function = target.partition(":")
        path = ROOT / Path(*module.split(".")) / "__init__.py"
        tree = ast.parse(path.read_text(encoding="utf-8"))
        top_imports = [n for n in tree.body if isinstance(n, (ast.Import, ast.ImportFrom))]
        assert all(isinstance(n, ast.ImportFrom) and n.module == "srs_sim" or
                   isinstance(n, ast.Import) and n.names[0].name == "sys" for n in top_imports), name
        assert any(isinstance(n, ast.FunctionDef) and n.name == function for n in tree.body), name


def package_source(destination: Path) -> None:
    """The package's files, as a ROS workspace's src/srs_sim would hold them."""
    ignore = shutil.ignore_patterns("__pycache__", "*.nbi", "*.nbc", "*.egg-info")
    for name in ("setup.py", "setup.cfg", "package.xml"):
        shutil.copy2(ROOT / name, destination / name)
    for folder in ("srs_sim", "config", "launch", "resource"):
        shutil.copytree(ROOT / folder, destination / folder, ignore=ignore)


def test_colcon_build_installs_the_ament_index_marker_share_and_the_executables(tmp_path):
    colcon = Path(sys.executable).parent / "colcon"
    assert colcon.exists(), f"{colcon}: colcon-core comes with requirements-dev.txt (make venv)"
    source = tmp_path / "ws" / "src" / "srs_sim"
    source.mkdir(parents=True)
    package_source(source)
    env = dict(os.environ, COLCON_HOME=str(tmp_path / "colcon_home"), PATH=f"{colcon.parent}{os.pathsep}"
               f"{os.environ.get('PATH', '')}")
    result = subprocess.run([str(colcon), "build", "--event-handlers", "console_direct-"], cwd=tmp_path / "ws",
                            env=env, capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    prefix = tmp_path / "ws" / "install" / "srs_sim"
    assert (prefix / "share" / "ament_index" / "resource_index" / "packages" / "srs_sim").is_file()
    share = prefix / "share" / "srs_sim"
    assert (share / "package.xml").read_bytes() == PACKAGE_XML.read_bytes()
    assert sorted(p.name for p in (share / "config").iterdir()) == sorted(p.name for p in (ROOT / "config").glob("*.yaml"))
    assert sorted(p.name for p in (share / "launch").iterdir()) == sorted(
        p.name for p in (ROOT / "launch").glob("*.launch.py"))
    for name in EXECUTABLES:
        executable = prefix / "lib" / "srs_sim" / name
        assert executable.is_file() and executable.stat().st_mode & stat.S_IXUSR, name
    # The installed package finds its default params file through the ament index, as ros2 run gives it.
    site = next(prefix.glob("lib/python3*/site-packages"))
    check = subprocess.run([sys.executable, "-c", "from srs_sim.default_params import default_params_path; "
                            "print(default_params_path())"], capture_output=True, text=True, timeout=120,
                           env=dict(os.environ, PYTHONPATH=str(site), AMENT_PREFIX_PATH=str(prefix)), cwd=tmp_path)
    assert check.returncode == 0, check.stderr
    assert Path(check.stdout.strip()) == share / "config" / "well_62_39.yaml"


@pytest.mark.parametrize("name", EXECUTABLES)
def test_the_installed_executables_refuse_a_bad_parameter_in_one_line(tmp_path, name):
    """What ros2 run starts is the console script: here the venv's, the same entry point."""
    script = Path(sys.executable).parent / name
    args = {"well_node": ["-p", "drive.spm:=99.0"], "unit_node": ["-p", "unit.command_lead:=-1.0"],
            "poc_node": ["-p", "strokes_below:=11"]}[name]
    result = subprocess.run([str(script), "--ros-args", *args], capture_output=True, text=True, timeout=120,
                            cwd=tmp_path)
    assert result.returncode == 2 and "Traceback" not in result.stderr, result.stderr
    assert args[1].split(":=")[0] in result.stderr
