"""The library on disk: Parquet part files, one row a card, arrays as list columns, units in the schema.

A library folder holds ``library.json`` (the arguments that made it: space
file and its text, seed, count) and ``part-<first>-<last>.parquet`` files,
each the rows of samples ``first..last`` (inclusive) in index order. A part
is written to a temporary name, flushed and fsynced, then renamed: a part
file under its final name is always complete, so a run that is stopped
leaves whole parts only, and a restart reads which indices are done from
the part names and runs the rest. The field metadata ``unit`` of each
column carries its unit, and the schema's metadata ``srs_sim.units`` all of
them as JSON (``pyarrow.parquet.read_schema(path).metadata``).
"""

from __future__ import annotations

import json
import os
import re

import pyarrow as pa
import pyarrow.parquet as pq

ARRAY = pa.list_(pa.float64())
# (column, arrow type, unit); the arrays are at ``card_dt`` steps over one stroke, without the closing sample.
COLUMNS = (
    ("index", pa.int64(), ""), ("class", pa.string(), ""), ("conditions", pa.list_(pa.string()), ""),
    ("surface_position", ARRAY, "m"), ("surface_load", ARRAY, "N"),
    ("pump_position", ARRAY, "m"), ("pump_load", ARRAY, "N"),
    ("diagnosed_position", ARRAY, "m"), ("diagnosed_load", ARRAY, "N"), ("diagnosis_error", pa.string(), ""),
    ("card_dt", pa.float64(), "s"), ("period", pa.float64(), "s"),
    ("fillage", pa.float64(), ""), ("pump_card_fillage", pa.float64(), ""), ("diagnosed_fillage", pa.float64(), ""),
    ("gas_fraction", pa.float64(), ""), ("pump_intake_pressure", pa.float64(), "Pa"),
    ("fluid_level", pa.float64(), "m"), ("pprl", pa.float64(), "N"), ("mprl", pa.float64(), "N"),
    ("peak_torque", pa.float64(), "N*m"), ("goodman_loading", pa.float64(), ""),
    ("produced_liquid", pa.float64(), "m^3"), ("intake_liquid", pa.float64(), "m^3"),
    ("plunger_stroke", pa.float64(), "m"), ("friction_energy", pa.float64(), "J"),
    ("steady", pa.bool_(), ""), ("strokes", pa.int64(), ""), ("stroke_difference", pa.float64(), ""),
    ("tubing_anchored", pa.bool_(), ""), ("pump_tagging", pa.bool_(), ""), ("tag_contact_force", pa.float64(), "N"),
    ("worn_pump_clearance", pa.float64(), "m"), ("traveling_valve_leak_area", pa.float64(), "m^2"),
    ("standing_valve_leak_area", pa.float64(), "m^2"), ("gas_slug_ratio", pa.float64(), ""),
    ("parted_rod_depth", pa.float64(), "m"),
    ("unit", pa.string(), ""), ("rod_design", pa.string(), ""), ("survey", pa.string(), ""),
    ("pump_depth", pa.float64(), "m"), ("pump_tvd", pa.float64(), "m"), ("plunger_diameter", pa.float64(), "m"),
    ("spm", pa.float64(), "1/min"), ("stroke_length", pa.float64(), "m"), ("fluid_density", pa.float64(), "kg/m^3"),
    ("parameters", pa.string(), "JSON: every parameter of the table, SI units (srs-sim params)"),
)
UNITS = {name: unit for name, _, unit in COLUMNS}
SCHEMA = pa.schema([pa.field(name, kind, metadata={"unit": unit}) for name, kind, unit in COLUMNS],
                   metadata={"srs_sim.units": json.dumps(UNITS)})
PART = re.compile(r"^part-(\d{7})-(\d{7})\.parquet$")
MANIFEST = "library.json"


class LibraryMismatch(ValueError):
    """A folder that holds another library (other arguments) than the one asked for."""


def part_name(first: int, last: int) -> str:
    return f"part-{first:07d}-{last:07d}.parquet"


def write_part(folder: str, rows: list) -> str:
    """Write ``rows`` (dicts of COLUMNS, consecutive indices in order) as one part, atomically; its path."""
    table = pa.Table.from_pylist([{name: row[name] for name, _, _ in COLUMNS} for row in rows], schema=SCHEMA)
    final = os.path.join(folder, part_name(rows[0]["index"], rows[-1]["index"]))
    temporary = final + f".tmp{os.getpid()}"
    with open(temporary, "wb") as stream:
        pq.write_table(table, stream)
        stream.flush()
        os.fsync(stream.fileno())
    os.replace(temporary, final)
    directory = os.open(folder, os.O_RDONLY)
    try:
        os.fsync(directory)  # the rename itself survives a crash
    finally:
        os.close(directory)
    return final


def done_indices(folder: str) -> set:
    """Indices of the samples in complete parts of ``folder`` (temporary files of a stopped run are removed)."""
    done = set()
    for name in os.listdir(folder):
        match = PART.match(name)
        if match:
            done.update(range(int(match.group(1)), int(match.group(2)) + 1))
        elif ".parquet.tmp" in name:
            os.remove(os.path.join(folder, name))
    return done


def open_library(folder: str, manifest: dict) -> None:
    """Create ``folder`` with its manifest, or check that the one there is the same (LibraryMismatch if not)."""
    os.makedirs(folder, exist_ok=True)
    path = os.path.join(folder, MANIFEST)
    if os.path.exists(path):
        with open(path, encoding="utf-8") as stream:
            there = json.load(stream)
        if there != manifest:
            changed = sorted(k for k in set(there) | set(manifest) if there.get(k) != manifest.get(k))
            raise LibraryMismatch(f"{folder}: holds a library of other arguments ({', '.join(changed)} differ): "
                                  "allowed is the same --count, --seed and space to continue it, or another --out")
        return
    temporary = path + ".tmp"
    with open(temporary, "w", encoding="utf-8") as stream:
        json.dump(manifest, stream, indent=1, sort_keys=True)
        stream.flush()
        os.fsync(stream.fileno())
    os.replace(temporary, path)


def read_library(folder: str) -> pa.Table:
    """Every complete part of ``folder`` as one table, sorted by ``index``."""
    parts = sorted(name for name in os.listdir(folder) if PART.match(name))
    if not parts:
        return SCHEMA.empty_table()
    table = pa.concat_tables([pq.read_table(os.path.join(folder, name), schema=SCHEMA) for name in parts])
    return table.sort_by("index")
