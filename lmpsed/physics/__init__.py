"""The parameter relations of Vetsch (2012) and the empirical references it validates against.

Every function cites its thesis equation in its docstring, works in SI units and refuses physically
meaningless input with a ``ValueError`` naming the argument. Submodules by topic: ``sph`` (4.2), ``dem``
(4.3), ``mlj`` (4.4.1, A.3-A.4), ``friction`` (4.4.2), ``hydraulics`` (2.1, 3.4.2.3, 5.4), ``drag``
(3.4.2, 5.3) and ``buoyancy`` (3.4.1). The reference page docs/physics.md is generated from these docstrings
by docs/gen_physics_ref.py.
"""
from . import buoyancy, dem, drag, friction, hydraulics, mlj, sph
from .buoyancy import *  # noqa: F401,F403
from .dem import *  # noqa: F401,F403
from .drag import *  # noqa: F401,F403
from .friction import *  # noqa: F401,F403
from .hydraulics import *  # noqa: F401,F403
from .mlj import *  # noqa: F401,F403
from .sph import *  # noqa: F401,F403

MODULES = (sph, dem, mlj, friction, hydraulics, drag, buoyancy)
__all__ = [name for module in MODULES for name in module.__all__]
