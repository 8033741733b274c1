"""``srs-sim dataset-plot``: a grid of example cards of a library, one row a class, surface and pump card side by
side (matplotlib, Agg)."""

from __future__ import annotations

import os
import tempfile

from .card_table import read_library


def plot_card_grid(folder: str, out: str, per_class: int = 3) -> dict:
    """Draw up to ``per_class`` cards of every class of the library in ``folder`` to the PNG ``out``.

    Each row is a class (in the order of first appearance); each example is
    two panels, the surface card (polished-rod position [m], load [kN]) and
    the true pump card with the diagnosed one dashed. Returns class -> cards
    drawn ({} for a library without parts: nothing is written).
    """
    table = read_library(folder)
    if table.num_rows == 0:
        return {}
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    columns = table.select(["class", "surface_position", "surface_load", "pump_position", "pump_load",
                            "diagnosed_position", "diagnosed_load", "fillage"]).to_pylist()
    by_class: dict = {}
    for row in columns:
        examples = by_class.setdefault(row["class"], [])
        if len(examples) < per_class:
            examples.append(row)
    fig, axes = plt.subplots(len(by_class), 2 * per_class, figsize=(3.2 * per_class * 2, 2.2 * len(by_class)),
                             squeeze=False, constrained_layout=True)
    for r, (name, examples) in enumerate(by_class.items()):
        for k in range(per_class):
            surface, pump = axes[r, 2 * k], axes[r, 2 * k + 1]
            if k >= len(examples):
                surface.axis("off")
                pump.axis("off")
                continue
            row = examples[k]
            surface.plot(row["surface_position"] + row["surface_position"][:1],
                         [v / 1e3 for v in row["surface_load"] + row["surface_load"][:1]], linewidth=1.0)
            pump.plot(row["pump_position"] + row["pump_position"][:1],
                      [v / 1e3 for v in row["pump_load"] + row["pump_load"][:1]], linewidth=1.0, label="true")
            pump.plot(row["diagnosed_position"], [v / 1e3 for v in row["diagnosed_load"]], "--", linewidth=0.8,
                      label="diagnosed")
            surface.set_title(f"{name}: surface", fontsize=7)
            pump.set_title(f"pump, fillage {row['fillage']:.2f}", fontsize=7)
            for ax in (surface, pump):
                ax.tick_params(labelsize=6)
            if r == 0 and k == 0:
                pump.legend(fontsize=6)
        axes[r, 0].set_ylabel("load [kN]", fontsize=7)
    for ax in axes[-1]:
        ax.set_xlabel("position [m]", fontsize=7)
    handle, temporary = tempfile.mkstemp(suffix=".png", dir=os.path.dirname(os.path.abspath(out)))
    os.close(handle)
    try:
        fig.savefig(temporary, dpi=110)
        os.replace(temporary, out)
    finally:
        plt.close(fig)
        if os.path.exists(temporary):
            os.remove(temporary)
    return {name: len(examples) for name, examples in by_class.items()}
