"""The conditions a card can show, each with its physical cause; a class is one condition or a combination.

Each condition names the model's own mechanism that makes it (MODEL.md 3
and 4; the fault parameters of the table's ``faults`` group), what it
always sets, and which draws a SPACE.yaml class of it must give (its size).
A class name joins conditions with ``+`` (``fluid_pound+unanchored_tubing``):
the draws of every condition apply, in the order of :data:`CONDITIONS`.

Not a condition here: delayed valve closing. The ball valves have lift and
inertia (``pump/ball_valve``), but no test of this package shows their
closing lag as a card feature separate from the chamber's compression, so
no label of it is claimed (README, "Card library").
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Condition:
    """A pump or string condition: ``cause`` (the physics), ``sets`` (parameter values it always implies) and
    ``needs`` (the draws its class must give: its size)."""

    cause: str
    sets: tuple = ()
    needs: tuple = ()


CONDITIONS = {
    "full_pump": Condition("a submerged intake and little free gas: the barrel fills with liquid every stroke"),
    "fluid_pound": Condition(
        "the annulus liquid is drawn down to the pump intake (well.dynamic_fluid_level at the pump, a linear "
        "inflow below the pump's displacement): the barrel fills only with what flows in and the rest of the "
        "stroke with gas at casing pressure; the plunger hits the liquid on the downstroke",
        sets=(("reservoir.inflow", "linear"),), needs=("fill_target", "inflow_drawdown")),
    "gas_interference": Condition(
        "free gas at the intake (pump.gas_liquid_ratio) fills part of the barrel; it is compressed on the "
        "downstroke before the travelling valve opens", needs=("pump.gas_liquid_ratio",)),
    "gas_lock": Condition(
        "a gas slug (faults.gas_slug_ratio) at low intake pressure: the chamber's gas compressed to the bottom of "
        "the stroke does not reach the discharge pressure, the travelling valve stays shut and nothing is produced",
        needs=("faults.gas_slug_ratio",)),
    "traveling_valve_leak": Condition(
        "an orifice through the travelling valve (faults.traveling_valve_leak_area): tubing liquid leaks into the "
        "chamber while it is closed (the upstroke), so the plunger loses load and production",
        needs=("faults.traveling_valve_leak_area",)),
    "standing_valve_leak": Condition(
        "an orifice through the standing valve (faults.standing_valve_leak_area): chamber liquid leaks back to the "
        "intake while it is closed (the downstroke), so the travelling valve opens late",
        needs=("faults.standing_valve_leak_area",)),
    "worn_pump": Condition(
        "a worn barrel and plunger (faults.worn_pump_clearance): the larger radial gap leaks by the cube of the "
        "gap past the plunger on the upstroke", needs=("faults.worn_pump_clearance",)),
    "pump_tagging": Condition(
        "the plunger spaced at its lowest position (faults.pump_tagging): the rods' overtravel hits the "
        "standing-valve cage at the bottom of the stroke (tagging down; tagging up needs a spacing fault the "
        "model does not have)", sets=(("faults.pump_tagging", True),)),
    "parted_rod": Condition(
        "the string breaks at faults.parted_rod_depth: the polished rod carries only the rods above the break",
        needs=("parted_rod_fraction",)),
    "unanchored_tubing": Condition(
        "tubing not anchored at the pump (Eq. 26): it stretches with the fluid load, the plunger travels less",
        sets=(("tubing.anchored", False),)),
    "heavy_rod_friction": Condition(
        "a deviated hole (survey: a J or S profile) with a high rod-tubing Coulomb coefficient "
        "(rod_string.section_friction_coefficients: guides, paraffin): drag against the rods' motion",
        needs=("survey", "rod_string.section_friction_coefficients")),
}


def class_conditions(name: str) -> tuple:
    """The conditions of the class ``name`` (``a`` or ``a+b+...``), in :data:`CONDITIONS` order.

    Raises
    ------
    ValueError
        An unknown condition, a repeated one, or full_pump in a combination.
    """
    parts = name.split("+")
    for part in parts:
        if part not in CONDITIONS:
            raise ValueError(f"{part!r} is not a class; allowed are {', '.join(CONDITIONS)}, "
                             "or several joined by + for a combination")
    if len(set(parts)) != len(parts) or (len(parts) > 1 and "full_pump" in parts):
        raise ValueError(f"{name!r}: allowed is a combination of different conditions, without full_pump")
    return tuple(c for c in CONDITIONS if c in parts)


def missing_draws(conditions: tuple, draws: dict) -> list:
    """The draws the conditions need that ``draws`` (the class's own and the space's) does not give."""
    return [need for c in conditions for need in CONDITIONS[c].needs if need not in draws]
