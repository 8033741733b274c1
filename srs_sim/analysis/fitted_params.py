"""FITTED.yaml: the input params file with the fitted values put in, its comments kept, and what was fitted said.

The file is edited as text, so that every comment of the original (the
source of each value) stays; each fitted line says it was fitted and its
a-priori value, and a header says from which card, with what residual and
what the load cell's gain and offset were (those are not parameters of the
well and are not written as values). The result is read back with
``load_parameters``: a file that would not load, or would load other
values, is not written.
"""

from __future__ import annotations

import json
import os
import re
import tempfile

from srs_sim.model.parameters.parameter_declaration import ParameterError
from srs_sim.model.parameters.table import load_parameters, parameter_specs


def format_value(value) -> str:
    """A parameter's value as YAML: a float with 8 significant digits, a list of them in brackets."""
    return _formatted(value)


def _formatted(value) -> str:
    if isinstance(value, (tuple, list)):
        return "[" + ", ".join(_formatted(v) for v in value) + "]"
    text = f"{float(value):.8g}"
    return text if any(c in text for c in ".en") else text + ".0"


def _indent(line: str) -> int:
    return len(line) - len(line.lstrip(" "))


def _block_end(lines: list[str], start: int) -> int:
    """Index after the block of the mapping key at ``start``: the following lines indented deeper (or blank)."""
    level = _indent(lines[start])
    end = start + 1
    while end < len(lines) and (not lines[end].strip() or lines[end].lstrip().startswith("#")
                                or _indent(lines[end]) > level):
        end += 1
    while end > start + 1 and not lines[end - 1].strip():
        end -= 1
    return end


def _find_key(lines, key: str, begin: int, end: int, level: int | None) -> int | None:
    pattern = re.compile(rf"^(\s*){re.escape(key)}\s*:(\s|$)")
    for i in range(begin, end):
        match = pattern.match(lines[i])
        if match and (level is None or len(match.group(1)) == level):
            return i
    return None


def set_values(text: str, values: dict, notes: dict, literal: bool = False) -> str:
    """``text`` (a params file) with the dotted ``values`` set, each line commented with ``notes[name]``.

    ``literal``: the values are written exactly (JSON, a flow form of YAML: a float's shortest round trip, a
    bool, a string, a list), not with ``format_value``'s digits (for the command line's ``--set``).
    """
    def format_value(value) -> str:
        return json.dumps(list(value) if isinstance(value, tuple) else value) if literal else _formatted(value)

    lines = text.splitlines()
    roots = [i for i, line in enumerate(lines) if re.match(r"^\s*ros__parameters\s*:", line)]
    if not roots:
        raise ParameterError("the params file has no ros__parameters section to put the fitted values in")
    for name, value in values.items():
        group, _, key = name.rpartition(".")
        comment = f"  # {notes[name]}" if name in notes else ""
        placed = False
        for root in roots:
            root_end = _block_end(lines, root)
            child = _indent(lines[root]) + 2
            if group:
                g = _find_key(lines, group, root + 1, root_end, None)
                if g is None:
                    continue
                g_end = _block_end(lines, g)
                k = _find_key(lines, key, g + 1, g_end, None)
                if k is None:
                    lines.insert(g + 1, " " * (_indent(lines[g]) + 2) + f"{key}: {format_value(value)}{comment}")
                    placed = True
                    break
            else:
                k = _find_key(lines, key, root + 1, root_end, child)
                if k is None:
                    continue
            level = _indent(lines[k])
            old = lines[k].partition("#")[2].strip()
            if old and comment:
                comment += f"; was: {old}"
            end = k + 1
            while end < len(lines) and lines[end].strip().startswith("-") and _indent(lines[end]) >= level:
                end += 1  # a block list of the old value
            lines[k:end] = [" " * level + f"{key}: {format_value(value)}{comment}"]
            placed = True
            break
        if not placed:
            root = roots[0]
            child = " " * (_indent(lines[root]) + 2)
            new = [f"{child}{key}: {format_value(value)}{comment}"] if not group else \
                [f"{child}{group}:", f"{child}  {key}: {format_value(value)}{comment}"]
            lines[root + 1:root + 1] = new
    return "\n".join(lines) + "\n"


def write_fitted(params_path: str, out_path: str, values: dict, notes: dict, header: list[str],
                 overrides: dict | None = None, well=None) -> None:
    """Write FITTED.yaml: ``params_path`` with ``values`` set (``set_values``) under the ``header`` comment lines.

    ``overrides`` (the command line's ``--set``, dotted name -> value) are
    written too, exactly, so that the file is the well that was fitted; with
    ``well`` (a WellParameters) the file must load as exactly that well.

    Raises
    ------
    ParameterError
        The result does not load, or loads other values than ``values`` (or another well than ``well``).
    OSError
        The output cannot be written.
    """
    with open(params_path, encoding="utf-8") as stream:
        text = stream.read()
    overrides = {k: v for k, v in (overrides or {}).items() if k not in values}
    if overrides:
        text = set_values(text, overrides, {k: "set on the command line of srs-sim fit" for k in overrides},
                          literal=True)
    body = "".join(f"# {line}\n" for line in header) + set_values(text, values, notes)
    directory = os.path.dirname(os.path.abspath(out_path))
    fd, tmp = tempfile.mkstemp(prefix=".srs-sim-", suffix=".yaml", dir=directory)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as stream:
            stream.write(body)
        loaded = load_parameters(tmp)
        for name, value in values.items():
            written = loaded.get(name)
            expected = tuple(float(format_value(v)) for v in value) if isinstance(value, (tuple, list)) \
                else float(format_value(value))
            if written != expected:
                raise ParameterError(f"{out_path}: {name} would load as {written!r}, not the fitted {expected!r}")
        if well is not None and loaded != well:
            differ = [k for k in sorted(parameter_specs()) if loaded.get(k) != well.get(k)]
            raise ParameterError(f"{out_path}: would load another well than the one fitted ({', '.join(differ)})")
        os.replace(tmp, out_path)
        tmp = None
    finally:
        if tmp is not None:
            os.unlink(tmp)
