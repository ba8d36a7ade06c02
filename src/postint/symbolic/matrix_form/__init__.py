"""The matrix form of a method's step, for ``M u'' + C u' + K u = p(t)`` (eq. 1), and how it is
solved: exactly, once per method, written into its record (key ``matrix_form``, emitted as
``MATRIX_FORM`` in the kernel module).

One idea per module:

- :mod:`~postint.symbolic.matrix_form.form`: the step equations as block rows
  ``sum_j (a_j M + b_j dt C + c_j dt**2 K) z_j = ...`` in scaled variables
  (:func:`matrix_form`, :class:`MatrixForm`), refused with :class:`MatrixFormError` where they
  are not linear in M, C, K;
- :mod:`~postint.symbolic.matrix_form.field`: the exact arithmetic (:class:`Field`);
- :mod:`~postint.symbolic.matrix_form.plan`: the solve plan (:func:`solve_plan`): kinematic
  elimination, mass relations, blocks in triangular order;
- :mod:`~postint.symbolic.matrix_form.split`: a coupled pair ``(x, x')`` of first-order
  structure split into one ``N x N`` system per root (PI3's complex pair, the Pade steps);
- :mod:`~postint.symbolic.matrix_form.record`: the record entry (:func:`record_entry`).

Every name is importable from here, as it was from the one module this package replaces.
"""

from __future__ import annotations

from postint.symbolic.matrix_form.field import Field, _is_zero, _simp, _tidy
from postint.symbolic.matrix_form.form import (
    C_SYM,
    K_SYM,
    MATRICES,
    STATE_DIM,
    MatrixForm,
    MatrixFormError,
    Row,
    Triple,
    _add,
    _dim,
    _dims,
    _nonzero_triple,
    _scale,
    _zero_triple,
    matrix_form,
    step_system,
)
from postint.symbolic.matrix_form.plan import (
    Block,
    Plan,
    _Algebra,
    _blocks_in_order,
    _combine_sympy,
    _make_block,
    _mass_plans,
    _mass_relations,
    _perfect_matching,
    _plan_coefficients,
    _plan_cost,
    _plans,
    _to_sympy_row,
    solve_plan,
)
from postint.symbolic.matrix_form.record import _block_text, _entry, _row_text, _triple_text, record_entry
from postint.symbolic.matrix_form.split import _first_order_target, first_order, first_order_form

#: the private names too: tests and callers imported them from the one module
__all__ = [
    "C_SYM", "K_SYM", "MATRICES", "STATE_DIM", "Block", "Field", "MatrixForm", "MatrixFormError", "Plan", "Row",
    "Triple", "first_order", "first_order_form", "matrix_form", "record_entry", "solve_plan", "step_system",
    "_Algebra", "_add", "_block_text", "_blocks_in_order", "_combine_sympy", "_dim", "_dims", "_entry",
    "_first_order_target", "_is_zero", "_make_block", "_mass_plans", "_mass_relations", "_nonzero_triple",
    "_perfect_matching", "_plan_coefficients", "_plan_cost", "_plans", "_row_text", "_scale", "_simp",
    "_tidy", "_to_sympy_row", "_triple_text", "_zero_triple",
]
