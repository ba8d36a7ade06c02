"""Public import path of :mod:`postint.symbolic.symbols` (``postint.symbols.parse``):
this name is the same module object."""

import sys

from postint.symbolic import symbols as _module

sys.modules[__name__] = _module
