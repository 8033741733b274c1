"""A measured surface card from a CSV file: one closed stroke, units named in the header.

The header names each column ``quantity_unit``: ``position_m`` or
``position_in`` / ``position_ft`` / ``position_cm``, ``load_N`` or
``load_kN`` / ``load_lbf`` / ``load_klbf``, and optionally ``t_s``. The
samples are in time order over one stroke; the last sample closes the card
(the first sample of the next stroke, as the simulator's strokes end), so
the period is ``t_last - t_first``. Positions are taken relative to the
bottom of the stroke (the card's lowest position is 0), loads as measured.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass

import numpy as np

POSITION_UNITS = {"m": 1.0, "cm": 0.01, "in": 0.0254, "ft": 0.3048}  # -> [m]
LOAD_UNITS = {"N": 1.0, "kN": 1e3, "lbf": 4.4482216152605, "klbf": 4448.2216152605}  # -> [N]
TIME_UNITS = {"s": 1.0}
QUANTITIES = {"position": POSITION_UNITS, "load": LOAD_UNITS, "t": TIME_UNITS}
MIN_POINTS = 50
SPM_TOLERANCE = 0.02  # the card's SPM against the params file's drive.spm, relative
STROKE_TOLERANCE = 0.05  # the card's stroke against drive.stroke_length, relative
# Closed: the jump from the last sample back to the first, in stroke and load-range units, is at most this,
# or three times the median step between samples (a coarse card's steps are long).
CLOSURE = 0.05


class CardError(ValueError):
    """A card file that cannot be used: the message names the file and what is wrong."""


@dataclass(frozen=True)
class MeasuredCard:
    """One measured surface card in SI units.

    position : polished-rod position above the bottom of the stroke, per sample  [m]
    load : polished-rod load, per sample  [N]
    spm : strokes per minute of the card (``--spm`` or its time column)  [1/min]
    source : the file it was read from
    time : sample times, or None without a time column  [s]
    """

    position: np.ndarray
    load: np.ndarray
    spm: float
    source: str
    time: np.ndarray | None = None

    @property
    def stroke(self) -> float:
        """Polished-rod stroke of the card  [m]."""
        return float(self.position.max() - self.position.min())

    @property
    def load_range(self) -> float:
        """PPRL - MPRL  [N]."""
        return float(self.load.max() - self.load.min())


def _columns(header: list[str], path: str) -> dict[str, tuple[int, float]]:
    """Quantity -> (column index, factor to SI) of the header, or CardError naming the column."""
    found: dict[str, tuple[int, float]] = {}
    for i, name in enumerate(header):
        name = name.strip()
        quantity, _, unit = name.rpartition("_")
        if quantity not in QUANTITIES:
            raise CardError(f"{path}: column {name!r} is unknown: allowed are position_<unit>, load_<unit> and t_s")
        units = QUANTITIES[quantity]
        if unit not in units:
            raise CardError(f"{path}: column {name!r}: unit {unit!r} is unknown for {quantity}: allowed are "
                            + ", ".join(f"{quantity}_{u}" for u in units))
        if quantity in found:
            raise CardError(f"{path}: column {name!r}: a second {quantity} column")
        found[quantity] = (i, units[unit])
    for quantity in ("position", "load"):
        if quantity not in found:
            raise CardError(f"{path}: no {quantity} column: the header needs {quantity}_<unit>, e.g. "
                            f"{'position_m or position_in' if quantity == 'position' else 'load_N or load_lbf'}")
    return found


def is_closed(position: np.ndarray, load: np.ndarray) -> bool:
    """Whether the last sample comes back to the first (``CLOSURE``), in units of the stroke and the load range."""
    x = (position - position.min()) / max(float(np.ptp(position)), 1e-12)
    y = (load - load.min()) / max(float(np.ptp(load)), 1e-12)
    steps = np.hypot(np.diff(x), np.diff(y))
    gap = math.hypot(x[-1] - x[0], y[-1] - y[0])
    return gap <= max(CLOSURE, 3.0 * float(np.median(steps)))


def read_card(path: str, spm: float | None = None, drive_spm: float | None = None) -> MeasuredCard:
    """Read and check a card CSV.

    Parameters
    ----------
    path : str
    spm : float, optional
        The card's strokes per minute; without it, from the time column.
    drive_spm : float, optional
        The params file's ``drive.spm``: the card's must agree within 2 %.

    Raises
    ------
    CardError
        Unreadable file, missing or unknown columns or units, fewer than 50
        points, a non-number or non-finite value, times not increasing, no
        SPM, an SPM off the params file's, a card that is not closed.
    """
    try:
        with open(path, newline="", encoding="utf-8") as stream:
            rows = [row for row in csv.reader(stream) if row and any(cell.strip() for cell in row)]
    except (OSError, UnicodeDecodeError) as exc:
        raise CardError(f"{path}: cannot read the card: {getattr(exc, 'strerror', None) or exc}") from None
    if not rows:
        raise CardError(f"{path}: empty file: expected a header such as position_m,load_N")
    columns = _columns(rows[0], path)
    data = {q: [] for q in columns}
    for line, row in enumerate(rows[1:], start=2):
        if len(row) != len(rows[0]):
            raise CardError(f"{path}: line {line}: {len(row)} values, the header has {len(rows[0])}")
        for quantity, (i, factor) in columns.items():
            try:
                value = float(row[i])
            except ValueError:
                raise CardError(f"{path}: line {line}: {rows[0][i].strip()} = {row[i]!r} is not a number") from None
            if not math.isfinite(value):
                raise CardError(f"{path}: line {line}: {rows[0][i].strip()} = {row[i].strip()} is not finite")
            data[quantity].append(value * factor)
    position = np.asarray(data["position"])
    load = np.asarray(data["load"])
    time = np.asarray(data["t"]) if "t" in data else None
    return checked_card(position, load, path, spm, drive_spm, time)


def checked_card(position: np.ndarray, load: np.ndarray, source: str, spm: float | None = None,
                 drive_spm: float | None = None, time: np.ndarray | None = None) -> MeasuredCard:
    """A MeasuredCard of samples read from ``source`` (a CSV, or a bag's stroke), checked as ``read_card`` says.

    Raises
    ------
    CardError
        Fewer than 50 points, a non-finite value, times not increasing, no
        SPM, an SPM off the params file's, a position that does not move, a
        card that is not closed.
    """
    count = len(load)
    if count < MIN_POINTS:
        raise CardError(f"{source}: {count} points: a card needs at least {MIN_POINTS}")
    for name, values in (("position", position), ("load", load)):
        if not np.all(np.isfinite(values)):
            bad = int(np.nonzero(~np.isfinite(values))[0][0])
            raise CardError(f"{source}: sample {bad + 1}: {name} = {values[bad]} is not finite")
    if time is not None and not np.all(np.diff(time) > 0):
        bad = int(np.nonzero(np.diff(time) <= 0)[0][0]) + 3
        raise CardError(f"{source}: line {bad}: t_s does not increase: the samples must be in time order")
    if not np.ptp(position) > 0:
        raise CardError(f"{source}: the position does not move: not a card")
    if not is_closed(position, load):
        raise CardError(f"{source}: the card is not closed: its last sample does not come back to the first "
                        "(one whole stroke is needed, the last sample the first of the next stroke)")
    if spm is None:
        if time is None:
            raise CardError(f"{source}: no t_s column: give the card's strokes per minute with --spm")
        spm = 60.0 / float(time[-1] - time[0])
    elif not (math.isfinite(spm) and spm > 0):
        raise CardError(f"--spm {spm}: allowed is a number of strokes per minute > 0")
    if drive_spm is not None and abs(spm - drive_spm) > SPM_TOLERANCE * drive_spm:
        raise CardError(f"{source}: the card's {spm:.4g} SPM differs from the params file's drive.spm = "
                        f"{drive_spm:.4g} by more than {SPM_TOLERANCE * 100:.0f} %: set drive.spm to the card's")
    return MeasuredCard(position - position.min(), load, float(spm), source, time)


def write_card(path: str, position: np.ndarray, load: np.ndarray, time: np.ndarray | None = None) -> None:
    """Write a card CSV in SI units (``t_s,position_m,load_N``, or without the time column)."""
    header = (["t_s"] if time is not None else []) + ["position_m", "load_N"]
    columns = ([time] if time is not None else []) + [position, load]
    with open(path, "w", newline="", encoding="utf-8") as stream:
        stream.write(",".join(header) + "\n")
        for values in zip(*columns):
            stream.write(",".join(f"{v:.9g}" for v in values) + "\n")
