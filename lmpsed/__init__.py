"""lmpsed: grain-scale simulation of sediment transport, SPH water and DEM grains on LAMMPS.

Roles, one module each: ``engine`` (LAMMPS instance, plugin, errors), ``plugin`` (C++ build), ``physics``
(the thesis' relations), ``scenario`` (case files), ``deck`` (LAMMPS input generation), ``runner`` (runs and
result files), ``analysis`` (metrics), ``cli`` (the ``lmpsed`` command).
"""
__version__ = "0.1.0"
