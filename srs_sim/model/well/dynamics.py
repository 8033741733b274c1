"""Equations of motion of the lumped rod string with its top and pump boundaries (Eq. 5, 7, 31).

The well as a hybrid system (``step_contract``): ``rhs(t, x, u)`` with the
polished-rod motion ``u = (s, ds/dt, d2s/dt2)`` as the input, the pump's
phase as the discrete state, and the constraints on the state applied here,
never by the time loop.

State layout: one array ``x`` shaped (wells, 2N + m), ``x[:, :N]`` node
displacements u (downward positive, from the unstretched string),
``x[:, N:2N]`` node velocities and ``x[:, 2N:]`` the pump's m states. The polished-rod displacement in the same
convention is ``u* = -s`` (s: polished-rod position, 0 at the bottom of the
stroke, upward positive).

Top boundary (MODEL.md section 1):
  * absorber: node 0 is free and joined to the polished rod by k0 and c0
    (Eq. 5, first row); the polished-rod load is the absorber force.
  * rigid: node 0 follows the polished rod exactly (``constrain`` puts it
    there at the end of every step); the polished-rod load is node 0's
    reaction, ``W_0 + T_0 + drag_0 - m_0*a_0``.

The pump's liquid force acts on the bottom node; while a pump holds the
plunger still (closed incompressible chamber) the bottom node does not move.

In a deviated well every node also feels the rod-tubing Coulomb drag of its
side load (``rod_tubing_friction``), computed in the same compiled pass.

What the integrator needs for its step: ``highest_frequency`` (the string's
stiffness with the absorber and the pump's chamber spring), ``decay_rate``
(the linearised rod-fluid drag plus the rate of the regularized Coulomb drag
at its stated load bound) and ``stiff_part`` (the absorber damper on v_0,
which an exponential integrator takes exactly).
"""

from __future__ import annotations

import numpy as np

from ..rods.chain_kernel import chain_end_forces, chain_rhs
from ..rods.internal_damping import InternalDamping, mean_rod_speed
from .factories import make_pump
from ..parameters.table import WellParameters
from ..rods.rod_friction import RodFrictionModel
from ..rods.rod_string import build_rod_string, polished_rod_area, tubing_pressure
from ..rods.rod_tubing_friction import RodTubingFriction, rod_tubing_outputs
from ..time.sample_rows import derive, fill_drive_and_tapers, fill_raw, row_width
from ..time.step_contract import DriveState, Motion, Observation, Pump, StiffPart
from ..rods.string_stiffness import highest_frequency, static_displacement


class RodStringDynamics:
    """rhs, constraints, events, static equilibrium and outputs of one well configuration (``HybridDynamics``)."""

    def __init__(self, p: WellParameters, wells: int = 1):
        self.params = p
        self.wells = wells
        self.geometry = g = build_rod_string(p)
        self.n = g.node_count
        self.friction = RodFrictionModel(p, g)
        self.pump: Pump = make_pump(p, g)
        self.internal_damping = InternalDamping(p, g, self.friction, p.absorber.enabled,
                                                self.pump.viscous_friction(mean_rod_speed(p)))
        self.time_step = None  # set_time_step: the step the internal damping's implicit update is made for
        self.absorber = p.absorber.enabled
        self.k0 = p.absorber.stiffness
        self.c0 = p.absorber.damping
        self.k = g.element_stiffness
        self.inv_mass = 1.0 / g.node_mass
        self.static_force = g.static_force
        form, coefficient, exponent = self.friction.kernel_arguments()
        self._drag = (form, coefficient, exponent, p.rod_friction.regularization_velocity)
        # The largest static effective tension: at the top, the rods hanging with the fluid load on the plunger.
        static_top_load = (float(np.sum(g.static_force)) + self.pump.static_force() + self.pump.fluid_load
                           + p.wellhead.tubing_pressure * polished_rod_area(p))
        self.tubing_friction = RodTubingFriction(p, g, static_top_load, rate_cap=self.highest_frequency())
        self._coulomb = self.tubing_friction.kernel_arguments()
        self.pump.set_rate_limit(0.5 * self.highest_frequency())  # the valve balls: what the step resolves (ball_valve)
        self._stuffing_box = (p.wellhead.stuffing_box_friction, 1.0 / p.wellhead.stuffing_box_velocity_scale)
        # Filled by rod_tubing_outputs at every sample (zeros in a vertical well).
        self._coulomb_buffers = (np.zeros((wells, self.n - 1)), np.zeros(wells), np.zeros(wells))
        self._stiff = None
        if self.absorber and self.c0 > 0.0:
            # The absorber damper acting on v_0: dv_0/dt = -(c0/m_0)*v_0 + ...
            self._stiff = (np.array([self.n]), np.full((wells, 1), -self.c0 * self.inv_mass[0]))
        # A pump without continuous states has nothing to integrate: its force is the phase's.
        self._pump_rhs = self.pump.rhs if self.pump.state_count else None
        self._bottom_buffer = np.empty(wells)
        counters = self.pump.counter_columns  # cumulative SV and produced liquid
        self._counter_column = ((2 * self.n + counters[0], 2 * self.n + counters[1])
                                if counters is not None else (-1, -1))
        names = self.pump.state_names
        self._ball_column = 2 * self.n + names.index("standing_ball_lift") if "standing_ball_lift" in names else -1
        self.plunger_reference = 0.0  # set by reset, after the static solve
        # The first element of every taper below the top one: its force is logged with each sample.
        sections = g.element_section
        self.taper_top_elements = np.array([int(np.argmax(sections == j)) for j in range(1, int(sections.max()) + 1)],
                                           dtype=np.int64)
        self.row_width = row_width(self.taper_top_elements.size)
        self._no_drive_state = (np.zeros((wells, 4)), np.zeros(wells), 0.0, np.zeros(wells, dtype=bool))
        self.set_phase(self.pump.initial_phase(wells))

    # -- set-up ------------------------------------------------------------
    def reset(self, p: WellParameters) -> np.ndarray:
        """Take ``p``, the pump's initial phase and plunger reference; returns the initial state."""
        self.apply_runtime(p)
        x = self.initial_state()
        self.plunger_reference = self.static_displacement(self.pump.static_force())[-1]
        self.pump.set_plunger_reference(self.plunger_reference)
        self.set_phase(self.pump.initial_phase(self.wells))
        return x

    def set_time_step(self, h: float) -> None:
        """The model step, for the implicit update of the internal damping after each step (``constrain``)."""
        self.time_step = h
        self.internal_damping.prepare(self.k, h)

    def stiff_part(self) -> StiffPart:
        """(state columns, coefficients (wells, k)) of the diagonal stiff part: the absorber damper on v_0, or None."""
        return self._stiff

    def highest_frequency(self) -> float:
        """Largest undamped natural frequency of the intact discrete string with its boundaries  [rad/s]."""
        return highest_frequency(self.geometry.element_stiffness, self.geometry.node_mass, self.pump.stiffness(),
                                 self.k0 if self.absorber else None)

    def decay_rate(self) -> float:
        """Largest linearised damping rate d(F/m)/dv of the rod-fluid drag, the plunger's fluid friction and the
        rod-tubing Coulomb drag  [1/s].

        They act on the same nodes, so the sum of their largest rates bounds
        the rate of any node.
        """
        mass = self.geometry.node_mass
        # The plunger's dry friction is not in it: its ramp's rate is at most sqrt(k_e/m) of the bottom
        # node on its element (pump_chamber), below the string's highest frequency (Rayleigh), so never the step's.
        # Its fluid friction is: lambda_pl/m of the bottom node (Eq. 17, exact for a Newtonian liquid; for a power
        # law the slope at the design's mean rod speed), on top of the rods' drag on that node. A viscous crude
        # (K ~ 18 Pa*s on #62-39's 4 m elements: lambda_pl ~ 2.6e4 N*s/m on a 6 kg node) sets the step there;
        # left out, RK4 diverged within 50 steps.
        plunger = self.pump.viscous_friction(mean_rod_speed(self.params)) / mass[-1]
        return self.friction.linearized_rate(mass) + plunger + self.tubing_friction.decay_rate(mass)

    def initial_state(self) -> np.ndarray:
        """Static equilibrium at the bottom of the stroke (or zero, the paper's Eq. 33)."""
        x = np.zeros((self.wells, 2 * self.n + self.pump.state_count))
        x[:, 2 * self.n:] = self.pump.initial_state(self.wells)
        if self.params.rod_string.initial_state == "zero":
            return x
        x[:, :self.n] = self.static_displacement(self.pump.static_force())
        return x

    def static_displacement(self, bottom_force: float, top_position: float = 0.0) -> np.ndarray:
        """Node displacements of the intact string at rest with the polished rod at ``top_position`` (s)  [m].

        A parted rod (a fault) is a run-time event: the start is the intact string.
        """
        force = self.geometry.static_force.copy()
        force[-1] += bottom_force
        return static_displacement(self.geometry.element_stiffness, force, self.k0 if self.absorber else None,
                                   top_position)

    def apply_runtime(self, p: WellParameters) -> None:
        """Take run-time parameters (faults, tubing anchor) into the running model; the state is kept."""
        self.params = p
        self.pump.apply(p)
        self.k = self.geometry.element_stiffness.copy()
        self.static_force = self.geometry.static_force.copy()
        depth = p.faults.parted_rod_depth
        if depth > 0.0:
            # The element containing the break carries nothing, and the liquid now
            # presses on both new faces (true-force form): up on the upper part's end,
            # down on the lower part's top. With lumped masses each part keeps half of
            # that element: a break in mid-element splits the mass exactly.
            e = min(np.searchsorted(self.geometry.depth, depth) - 1, self.k.size - 1)
            self.k[e] = 0.0
            face = self.geometry.element_area[e] * float(tubing_pressure(p, self.geometry.tvd(depth)))
            self.static_force[e] -= face
            self.static_force[e + 1] += face
        if self.time_step is not None:
            self.internal_damping.prepare(self.k, self.time_step)  # the parted element carries no viscous force
        self.set_phase(self.phase)

    # -- the step ----------------------------------------------------------
    def set_phase(self, phase: np.ndarray) -> None:
        """Make ``phase`` the pump's phase and fix the constants it implies for the rhs."""
        self.phase = phase
        self._bottom_force = self.pump.step_force(phase)
        self._free_bottom = (~self.pump.held(phase)).astype(float)

    def rhs(self, t, x: np.ndarray, u: Motion) -> np.ndarray:
        """dx/dt for the state x at time t with the polished-rod motion u (Eq. 31), by the compiled chain kernel."""
        s, sv, sa = u
        dx = np.empty_like(x)
        bottom = self._bottom_force
        if self._pump_rhs is not None:
            bottom = self._bottom_buffer  # filled here, read by chain_rhs right below
            self._pump_rhs(x, self.phase, bottom, dx)
        return chain_rhs(x, self.n, self.k, self.static_force, bottom, self.inv_mass, *self._drag, *self._coulomb,
                         self.absorber, self.k0, self.c0, s, sv, sa, self._free_bottom, dx)

    def observe(self, t, x: np.ndarray, u: Motion) -> Observation:
        """End forces, the pump's outputs and its event values at (t, x, u)."""
        prl, hold = self.end_forces(t, x, u)
        force, pressure, events, intake, level = self.pump.outputs(self.phase, x, hold)
        return Observation(events, prl, hold, force, pressure, intake, level)

    def on_event(self, x: np.ndarray, which: np.ndarray, hit: np.ndarray) -> None:
        """In the wells ``hit``, event column ``which`` fired at state x: the pump changes phase.

        The pump adjusts its states (a chamber whose valve opened equalizes
        with its line) and a phase that holds the plunger stops it.
        """
        old_phase = self.phase
        new_phase = np.where(hit, self.pump.transition(old_phase, which), old_phase)
        self.pump.after_transition(x, old_phase, new_phase)
        x[:, 2 * self.n - 1] *= (~self.pump.held(new_phase)) | ~hit  # a held plunger stands still
        self.set_phase(new_phase)

    def constrain(self, t: float, x: np.ndarray, u: Motion) -> None:
        """End of a model step: a rigid top node sits exactly on the polished rod; the pump's contacts hold;
        the string's internal damping takes its implicit step over the step just made (``internal_damping``).
        """
        self.pump.constrain(x)
        if not self.absorber:
            s, sv, _ = u
            x[:, 0] = -s
            x[:, self.n] = -sv
        self.internal_damping.damp(x, self.n, self._free_bottom)

    def sample(self, t: float, x: np.ndarray, u: Motion, observed: Observation,
               drive_state: DriveState | None) -> np.ndarray:
        """Raw log row (wells, row_width) at (t, x, u) with the drive's state; :meth:`derive` makes samples of it."""
        s, sv, _ = u
        row = np.empty((self.wells, self.row_width))
        power, peak = self._coulomb_outputs(x)[1:]
        fill_raw(row, t, s, sv, observed.polished_rod_load, x, self.n, self.plunger_reference,
                 observed.pump_force, observed.pump_pressure, observed.intake_pressure, observed.fluid_level,
                 self.phase, self._counter_column, power, peak, self._ball_column)
        if drive_state is None:
            fill_drive_and_tapers(row, *self._no_drive_state, False, self.taper_top_elements, self.k,
                                  self.internal_damping.viscous_stiffness, self.n, x)
        else:
            fill_drive_and_tapers(row, drive_state.state, drive_state.supply_frequency, float(drive_state.running),
                                  drive_state.brake_applied, True, self.taper_top_elements, self.k,
                                  self.internal_damping.viscous_stiffness, self.n, x)
        return row

    def derive(self, raw: np.ndarray) -> np.ndarray:
        """Sample rows (..., SAMPLE_FIELDS + drive state + taper tops) from raw log rows."""
        return derive(raw, self.pump)

    # -- outputs -----------------------------------------------------------
    def end_forces(self, t, x: np.ndarray, u: Motion):
        """(polished-rod load tension +, pump holding force downward +) per well  [N]."""
        s, sv, sa = u
        prl = np.empty(self.wells)
        hold = np.empty(self.wells)
        chain_end_forces(x, self.n, self.k, self.internal_damping.viscous_stiffness, self.static_force,
                         self.geometry.node_mass, *self._drag, *self._coulomb, self.absorber, self.k0, self.c0,
                         s, sv, sa, *self._stuffing_box, prl, hold)
        return prl, hold

    def axial_force(self, x: np.ndarray) -> np.ndarray:
        """True axial force (tension +) in every element, elastic plus viscous, top to bottom  [N], (wells, N-1)."""
        u, v = x[:, :self.n], x[:, self.n:2 * self.n]
        return self.k * (u[:, 1:] - u[:, :-1]) + self.internal_damping.viscous_stiffness * (v[:, 1:] - v[:, :-1])

    def side_load(self, x: np.ndarray) -> np.ndarray:
        """Soft-string side load of the rods on the tubing in every element, top to bottom  [N/m], (wells, N-1).

        Zero in a vertical well (and where the friction coefficients are all 0,
        where the model does not compute it).
        """
        return self._coulomb_outputs(x)[0].copy()

    def _coulomb_outputs(self, x: np.ndarray):
        """(side load (wells, N-1) [N/m], Coulomb power dissipated (wells,) [W], largest side load (wells,) [N/m]).

        The arrays are buffers that the next call overwrites.
        """
        if self._coulomb[0]:
            rod_tubing_outputs(x, self.n, self.k, *self._coulomb[1:], *self._coulomb_buffers)
        return self._coulomb_buffers

    def energy(self, x: np.ndarray) -> np.ndarray:
        """Kinetic + strain + potential energy of the constant forces  [J], (wells,).

        Potential of the constant nodal forces (weight, shoulder pressure and a
        constant pump force) is ``-F.u``; exact for conservative runs only.
        """
        n = self.n
        u, v = x[:, :n], x[:, n:2 * n]
        kinetic = 0.5 * np.sum(self.geometry.node_mass * v ** 2, axis=1)
        strain = 0.5 * np.sum(self.k * (u[:, 1:] - u[:, :-1]) ** 2, axis=1)
        forces = self.static_force.copy()
        forces[-1] += self.pump.static_force()
        potential = -u @ forces
        if self.absorber:
            strain = strain + 0.5 * self.k0 * u[:, 0] ** 2
        return kinetic + strain + potential
