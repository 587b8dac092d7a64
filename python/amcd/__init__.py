"""The AMCD workbench in Python: the same libraries as the ``amcd`` command line.

    import amcd
    case = amcd.Case(axial_warp=0.005, kaa=5965, integrator="rk4")  # case-file keys, file units
    r = amcd.simulate(case)              # r.status, r.intervals["GPPP"] (numpy), r.history
    lin = amcd.linearize(case, rpm=500)  # the `amcd linearize --json` document, matrices as numpy
    cam = amcd.campbell(case, rpm_max=3000, rpm_step=10)

Long calls release the GIL and stop on Ctrl-C (KeyboardInterrupt).
"""

from ._amcd import *  # noqa: F401,F403
from ._amcd import __version__  # noqa: F401
from ._requests import fit_warp, tune  # noqa: F401

__all__ = [name for name in dir() if not name.startswith("_")]
