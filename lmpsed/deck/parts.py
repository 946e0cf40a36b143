"""A deck part: what one concern (fluid model, walls, grains, coupling, an experiment's instruments, outputs)
adds to the LAMMPS deck. Lines carry an order key so that parts of different concerns interleave as LAMMPS needs
them (e.g. the fluid's integrators before the coupling's, the pair sub-styles in a fixed sequence); the combiner
(:func:`lmpsed.deck.make_deck`) sorts each list stably by it.

Order keys used (lower first):

- pair styles and their coefficients: 10 SPH base style, 20 hydrostatic split, 30 no-slip overlay, 35 eddy viscosity, 40 density
  diffusion, 50 artificial stress, 60 fluid-grain law, 70 granular contacts
- groups: 10 fluid, 20 grains, 30 grain surfaces, 40 union groups
- fixes: 10 SPH integrators, 15 grain-surface integrator, 20 vest sync, 25 split, 30 XSPH / shifting / Shepard,
  40 gravity, 50 walls, 60 instruments, 85 the forces kept for a resume (restart/forces: after every force fix),
  90 enforce2d
- outputs: 10 grain series, 20 instrument series, 30 fluid series, 35 wall energies, (thermo), 50 user series,
  60 dumps
"""
from __future__ import annotations

from dataclasses import dataclass, field

# the IDs of the fixes that carry a step's state through a restart file (src_plugins/restart_common.h): the deck
# writes them, a resume at a stage's start drops their state by ID (lmpsed.checkpoint.fresh_setup)
RESTART_FORCES, XSPH, SHIFT, GRAIN_SUBSTEP = "restart_forces", "xsph", "shift", "integrate_grains"
CARRIED_STATE_FIXES = (RESTART_FORCES, XSPH, SHIFT, GRAIN_SUBSTEP)


def rebalanced_by_neighbours(system) -> bool:
    """Whether the deck re-cuts the ranks' domains by neighbour weight as it runs (``fix balance ... weight neigh``,
    :func:`lmpsed.deck.neighbor_lines`): wherever there is water and no moving rigid grain (``fix rigid`` must come
    before a box-changing fix and is defined at its release)."""
    rigid = bool(system.surface_type) and any(not g.fixed for g in system.grains)
    return system.fluid is not None and not rigid


@dataclass
class Part:
    groups: list[tuple[int, str]] = field(default_factory=list)
    masses: list[str] = field(default_factory=list)
    pair_styles: list[tuple[int, str]] = field(default_factory=list)   # sub-style with its global arguments
    pair_coeffs: list[tuple[int, str]] = field(default_factory=list)   # "I J sub-style args"
    neighbor: list[str] = field(default_factory=list)                  # neigh_modify exclusions
    fixes: list[tuple[int, str]] = field(default_factory=list)
    outputs: list[tuple[int, str]] = field(default_factory=list)
    variables: list[tuple[int, str, str]] = field(default_factory=list)  # (order, series name, LAMMPS variable)
    arrays: list[tuple[str, str]] = field(default_factory=list)          # (series name, compute with a global array)
    stages: dict[float, list[str]] = field(default_factory=dict)        # release time -> commands
    files: dict[str, str] = field(default_factory=dict)                 # further input files
    untyped_pairs: bool = False     # some atom types have no pair sub-style (hybrid/overlay then, for `* * none`)


def combine(parts: list[Part]) -> Part:
    """One Part from several, each list sorted stably by its order key (parts in the given sequence)."""
    out = Part()
    for p in parts:
        for name in ("groups", "masses", "pair_styles", "pair_coeffs", "neighbor", "fixes", "outputs", "variables",
                     "arrays"):
            getattr(out, name).extend(getattr(p, name))
        for t, cmds in p.stages.items():
            out.stages.setdefault(t, []).extend(cmds)
        out.files.update(p.files)
        out.untyped_pairs = out.untyped_pairs or p.untyped_pairs
    for name in ("groups", "pair_styles", "pair_coeffs", "fixes", "outputs", "variables"):
        getattr(out, name).sort(key=lambda item: item[0])
    return out


def pair_style_lines(part: Part) -> tuple[str, list[str]]:
    """The ``pair_style`` and ``pair_coeff`` lines: one style alone, or ``hybrid/overlay`` of all sub-styles."""
    styles = []
    for _, s in part.pair_styles:
        if s not in styles:
            styles.append(s)
    if not styles:
        raise ValueError("the case has neither fluid nor grains: nothing to simulate")
    coeffs = [f"pair_coeff {c}" for _, c in part.pair_coeffs]
    if len(styles) == 1 and not part.untyped_pairs:
        return styles[0], [c.replace(f" {styles[0].split()[0]} ", " ", 1) for c in coeffs]
    return "hybrid/overlay " + " ".join(styles), ["pair_coeff * * none"] + coeffs
