"""Observable columns, named in one place.

A run samples its observables every ``run.observe_every`` steps into rows of one device array
(float64, one row per sample, no host copy inside a chunk). Its columns are the kinematic ones of
``kernels/observe.py`` (``KINEMATIC_COLUMNS``) followed by the columns the scene's terms declare:
each term's energy (``Term.energy_column``, a per-particle energy [J] summed) and its other
``Term.columns()`` (e.g. the neo-Hookean ``min_J``). ``Observables`` launches their reductions and
names them; the guards, the stop rule and ``Result`` read columns by name.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import warp as wp

from . import kernels_loader
from .kernels_loader import KINEMATIC_COLUMNS

#: units of the kinematic columns
KINEMATIC_UNITS = {"kinetic_energy_vertical": "J", "kinetic_energy_lateral": "J", "mass_moment_z": "kg m",
                   "momentum_z": "kg m/s", "radial_extent": "m", "min_z": "m", "nonfinite": "1"}
#: the kinetic-energy columns (the total energy adds the terms' energy columns to them)
KINETIC_COLUMNS = ("kinetic_energy_vertical", "kinetic_energy_lateral")


@dataclass
class Column:
    """A term's observable column: ``array`` (N,) per particle, reduced by ``reduce`` ("sum" or
    "min") into the column ``name`` [unit]; ``energy``: the column is part of the total energy."""

    name: str
    array: wp.array
    reduce: str
    unit: str
    energy: bool = False


class Observables:
    """The observable rows of a run: ``obs`` (rows, ncol) float64 on the device, ``names`` its
    columns, ``energy_columns`` those summed into the total energy (kinetic ones included)."""

    def __init__(self, model, terms, rows: int):
        cols: list[Column] = []
        for t in terms:
            if t.energy_column is not None:
                cols.append(Column(t.energy_column, t.energy, "sum", "J", energy=True))
            cols.extend(t.columns())
        names = list(KINEMATIC_COLUMNS) + [c.name for c in cols]
        if len(set(names)) != len(names):
            raise ValueError(f"two terms declare one observable column: {names}")
        self.model = model
        self.terms = list(terms)
        self.columns = cols
        self.names = names
        self.units = dict(KINEMATIC_UNITS, **{c.name: c.unit for c in cols})
        self.energy_columns = list(KINETIC_COLUMNS) + [c.name for c in cols if c.energy]
        init = np.zeros((rows, len(names)))
        for j, n in enumerate(names):
            if n == "min_z" or any(c.name == n and c.reduce == "min" for c in cols):
                init[:, j] = np.inf
        self.k = kernels_loader.get(model.scalar)
        self.obs = wp.zeros((rows, len(names)), dtype=wp.float64, device=model.device)
        self.obs_init = wp.array(init, dtype=wp.float64, device=model.device)
        self._first = len(KINEMATIC_COLUMNS)
        self._cmds = {}      # the recorded launches of each state (record)

    def index(self, name: str) -> int:
        return self.names.index(name)

    def reset(self):
        """Set every row to its initial value (0, or +inf for min columns)."""
        wp.copy(self.obs, self.obs_init)

    def record(self, state, row: int):
        """Reduce every column of row ``row`` (device launches only)."""
        m = self.model
        for t in self.terms:
            t.update_energy(m, state)
        # the launches recorded once a state and replayed with the row set (no argument packing)
        launches = self._cmds.get(state.x.ptr)
        if launches is None:
            launches = [wp.launch(self.k.observe_kinematics, m.count, device=m.device,
                                  inputs=[state.x, state.v, m.mass, int(row)], outputs=[self.obs], record_cmd=True)]
            for j, c in enumerate(self.columns):
                kern = self.k.observe_sum if c.reduce == "sum" else self.k.observe_min
                launches.append(wp.launch(kern, m.count, device=m.device, inputs=[c.array, int(row), self._first + j],
                                          outputs=[self.obs], record_cmd=True))
            self._cmds[state.x.ptr] = launches
        launches[0].set_param_at_index(3, int(row))
        launches[0].launch()
        for cmd in launches[1:]:
            cmd.set_param_at_index(1, int(row))
            cmd.launch()

    @staticmethod
    def total_energy(rows: np.ndarray, names: list[str], energy_columns: list[str]) -> np.ndarray:
        """Kinetic plus every term's energy [J] of host rows (n, ncol)."""
        return sum(rows[:, names.index(n)] for n in energy_columns)
