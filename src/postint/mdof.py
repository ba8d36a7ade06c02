"""Public import path of :mod:`postint.numeric.mdof` (``postint.mdof.solve_modal``):
this name is the same module object."""

import sys

from postint.numeric import mdof as _module

sys.modules[__name__] = _module
