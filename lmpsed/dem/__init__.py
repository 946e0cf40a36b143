"""DEM grains on LAMMPS GRANULAR (Vetsch 2012, section 4.3): material mapping (:mod:`.granular`), time step
(:mod:`.timestep`), single-grain experiments (:mod:`.cases`), thesis-model references (:mod:`.reference`),
bed preparation (:mod:`.bed`) and the LIGGGHTS cross-check engine (:mod:`.liggghts`)."""
from .granular import *  # noqa: F401,F403
from .timestep import *  # noqa: F401,F403
