"""``srs-sim bench --anchor PATH``: the single-well step against the C anchor, in one run on one core.

The anchor (``shared/bench/rod_anchor.c``, built with ``gcc -O2 -o
rod_anchor rod_anchor.c -lm``) is a plain fixed-step RK4 of a 500-element
string with an absorber whose damper is split off exactly, as ETDRK4 does
here. Run as ``rod_anchor N dt T 0 c0 1`` with this well's element count,
step and absorber damping, it prints its ``us/step``. This well's step is
measured with the absorber on (``measure``, the best of a few runs), and
the two take turns (A B B A) on the same core, because a shared host's
speed swings 1.5-2x between runs: only the ratio inside one run means
anything. The anchor leaves out what the model has and it has not (the
pump's chamber and valves, dry friction, the internal damping, the rows),
so the ratio is the cost of all of them plus Python's.
"""

from __future__ import annotations

import os
import re
import subprocess

from srs_sim.model.parameters.table import WellParameters

from .model_bench import measure, one_core

ANCHOR_LINE = re.compile(r"us/step=([0-9.eE+-]+)")


class AnchorError(ValueError):
    """The anchor could not be run or printed no ``us/step``: the message says which."""


def run_anchor(path: str, elements: int, dt: float, seconds: float, damping: float) -> float:
    """Microseconds per step the anchor binary at ``path`` prints for this string and step."""
    if not os.path.isfile(path) or not os.access(path, os.X_OK):
        raise AnchorError(f"--anchor {path}: not an executable file (build it: gcc -O2 -o rod_anchor "
                          "shared/bench/rod_anchor.c -lm)")
    try:
        out = subprocess.run([path, str(int(elements)), repr(float(dt)), repr(float(seconds)), "0",
                              repr(float(damping)), "1"],
                             capture_output=True, text=True, timeout=600, check=False)
    except (OSError, subprocess.TimeoutExpired) as exc:
        raise AnchorError(f"--anchor {path}: could not run it: {exc}") from None
    match = ANCHOR_LINE.search(out.stdout)
    if out.returncode != 0 or match is None:
        raise AnchorError(f"--anchor {path}: exit status {out.returncode}, no us/step in its output "
                          f"({(out.stdout + out.stderr).strip()[:200]!r})")
    return float(match.group(1))


def bench_anchor(params: WellParameters, path: str, seconds: float = 10.0, rounds: int = 3) -> dict:
    """Best us/step of this well (absorber on) and of the anchor, taking turns on one core, and their ratio."""
    well = params.with_values({"absorber.enabled": True})
    ours, anchor = [], []
    with one_core():  # the anchor, a child, inherits the core
        first = measure(well, seconds)
        elements, dt = first["elements"], first["dt"]
        ours.append(first["us_per_step"])
        for turn in range(rounds):
            anchor.append(run_anchor(path, elements, dt, seconds, params.absorber.damping))
            anchor.append(run_anchor(path, elements, dt, seconds, params.absorber.damping))
            if turn < rounds - 1:
                ours.append(measure(well, seconds)["us_per_step"])
        ours.append(measure(well, seconds)["us_per_step"])
    return {"elements": elements, "dt": dt, "us_per_step": min(ours), "anchor_us_per_step": min(anchor),
            "ratio_to_anchor": min(ours) / min(anchor), "rounds": rounds, "our_windows": ours,
            "anchor_windows": anchor, "goal_ratio": 1.3}


def format_anchor_bench(result: dict) -> str:
    return (f"single well ({result['elements']} elements, absorber on, dt {result['dt']:.6g} s): "
            f"{result['us_per_step']:.2f} us/step; C anchor (-O2, same string and step): "
            f"{result['anchor_us_per_step']:.2f} us/step; ratio {result['ratio_to_anchor']:.2f}x "
            f"(issue #24's goal <= {result['goal_ratio']:g}x; best of {len(result['our_windows'])} and "
            f"{len(result['anchor_windows'])} windows, taking turns on one core)")
