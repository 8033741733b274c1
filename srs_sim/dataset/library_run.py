"""A whole library: the samples ``0..count-1`` of a seed, run design by design, written part by part.

The unit of work is a design: the ``samples_per_design`` consecutive samples
that share one (``sample_draw``), run together (``design_run``) and written
as one Parquet part. A part already in the folder is not run again, so a
run that was stopped (SIGINT, a crash) continues where it stopped when it
is started again with the same arguments; a part is written whole or not at
all (``card_table.write_part``). Each sample's row depends only on (seed,
index) and the space, never on ``workers`` or on which other samples ran
with it, so any number of workers gives the same rows; the parts are read
back in index order.
"""

from __future__ import annotations

import concurrent.futures
import multiprocessing
import os
import time
from dataclasses import dataclass

from .card_table import done_indices, open_library, write_part
from .design_run import run_design
from .space_file import read_space


@dataclass
class LibraryProgress:
    """Where a run is: samples written (of ``total``), of them ``resumed`` found done at the start, the CPU time
    the samples run here cost [s] and the wall time since the start [s]."""

    total: int
    written: int = 0
    resumed: int = 0
    cpu_seconds: float = 0.0
    wall_seconds: float = 0.0

    @property
    def cards_per_core_second(self) -> float:
        run = self.written - self.resumed
        return run / self.cpu_seconds if self.cpu_seconds > 0.0 else float("nan")


def manifest_of(space_path: str, count: int, seed: int) -> dict:
    with open(space_path, encoding="utf-8") as stream:
        text = stream.read()
    return {"space": os.path.abspath(space_path), "space_text": text, "count": count, "seed": seed, "format": 1}


def design_chunks(samples_per_design: int, count: int) -> list:
    """The (first, last) indices of each design's samples, ``last`` inclusive, cut at ``count``."""
    return [(first, min(first + samples_per_design, count) - 1) for first in range(0, count, samples_per_design)]


def run_chunk(space_path: str, seed: int, first: int, last: int, folder: str) -> tuple:
    """Run samples ``first..last`` and write their part; (samples, CPU seconds)."""
    start = time.process_time()
    space = read_space(space_path)
    write_part(folder, run_design(space, seed, range(first, last + 1)))
    return last - first + 1, time.process_time() - start


def run_library(space_path: str, count: int, seed: int, folder: str, workers: int = 1, progress=None) -> LibraryProgress:
    """Run the library of ``seed`` (samples ``0..count-1`` of the space at ``space_path``) into ``folder``.

    Parameters
    ----------
    workers : processes that run designs (1: this process)
    progress : callable(LibraryProgress), called after every part, optional

    Raises
    ------
    card_table.LibraryMismatch
        ``folder`` holds a library of other arguments.
    """
    space = read_space(space_path)
    open_library(folder, manifest_of(space_path, count, seed))
    done = done_indices(folder)
    todo = [(a, b) for a, b in design_chunks(space.samples_per_design, count)
            if not all(i in done for i in range(a, b + 1))]
    state = LibraryProgress(total=count, written=count - sum(b - a + 1 for a, b in todo))
    state.resumed = state.written
    started = time.monotonic()

    def report(samples: int, cpu: float) -> None:
        state.written += samples
        state.cpu_seconds += cpu
        state.wall_seconds = time.monotonic() - started
        if progress is not None:
            progress(state)

    if progress is not None:
        progress(state)
    if workers <= 1:
        for a, b in todo:
            report(*run_chunk(space_path, seed, a, b, folder))
        return state
    context = multiprocessing.get_context("fork")  # the parent's imports and compiled kernels, at no cost
    with concurrent.futures.ProcessPoolExecutor(max_workers=workers, mp_context=context) as pool:
        futures = [pool.submit(run_chunk, space_path, seed, a, b, folder) for a, b in todo]
        try:
            for future in concurrent.futures.as_completed(futures):
                report(*future.result())
        except BaseException:
            pool.shutdown(wait=True, cancel_futures=True)
            raise
    return state
