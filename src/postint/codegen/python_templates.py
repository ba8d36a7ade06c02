"""The text templates of a kernel module (:mod:`.python`): its docstring and the public
functions of docs/interface.md with their docstrings, filled in with ``str.format`` per method.
"""

from __future__ import annotations


def _matrix_tail(name: str, which: str) -> str:
    """The end of :func:`amplification`'s and :func:`load_matrix`'s template: their errors and
    the call of the runtime for matrix ``which`` (``{pcall}`` left for the template's format)."""
    return f'''    Raises
    ------
    ValueError, TypeError
        Bad input or a parameter outside its range, naming it; a non-finite result
        (overflow); an unknown keyword (TypeError).
    """
    if unknown:
        _checks.unknown_keywords(_SPEC, "{name}", unknown)
    return _step.matrix(_SPEC, "{which}", Omega, dt, xi, ({{pcall}}))
'''


_MODULE_DOC = '''"""{title}.

Kernels of the time advance scheme ``y_{{n+1}} = A y_n + B r_n`` (eqs. 10-11) for
``u'' + 2 xi omega u' + omega**2 u = f(t)`` (eq. 4), generated from the exact
derivation; at ``xi = 0`` A is {eqA} and B {eqB}. The state is ``y = {ystate}``
(``STATES``).
{erratum}
``SAMPLES`` are the forcing sample times within a step, fractions of ``dt``
({eqS}){rounded}. Entries of A and B are evaluated in double-word arithmetic from
overflow-free forms (Horner in ``Omega`` for ``Omega <= 1`` and in ``1/Omega``
above), then rounded once: about one ulp for every ``Omega >= 0``.
``integrate`` runs the recursion in C (compiled on first use, see ``_native``)
or, without a compiler, in numpy.
"""
'''

_AMPLIFICATION = '''def amplification(Omega, dt, *, xi=0.0{kw}, **unknown):
    """The amplification matrix A of eq. (10); {eqA} at xi = 0.

    Parameters
    ----------
    Omega : array_like
        ``omega * dt`` (dimensionless), finite, >= 0.
    dt : array_like
        Step size (s), finite, > 0; broadcast with ``Omega``.
    xi : array_like, optional
        Damping ratio, >= 0 (default 0); broadcast with ``Omega``.
{pdoc}
    Returns
    -------
    ndarray, shape ``broadcast(Omega, dt, xi{pshape}) + ({n}, {n})``
        {arows}{acting} ``{yunits}``.

''' + _matrix_tail("amplification", "A")

_LOAD = '''def load_matrix(Omega, dt, *, xi=0.0{kw}, **unknown):
    """The load matrix B of eq. (11), ``L_n = B r_n``; {eqB} at xi = 0.

    ``r_n`` holds the force per unit mass at {at_samples} ({eqS}).

    Parameters
    ----------
    Omega, dt, xi{pnames} : array_like
        As for :func:`amplification`.

    Returns
    -------
    ndarray, shape ``broadcast(Omega, dt, xi{pshape}) + ({n}, {nS})``
        {brows}

''' + _matrix_tail("load_matrix", "B")

_STARTUP = '''def startup_matrices(Omega, dt, *, xi=0.0{kw}, **unknown):
    """The start-up steps ``integrate`` takes before its own step (A, B), in order: a tuple of
    ``(A, B, steps)``, each step's A and B (shapes as :func:`amplification`,
    :func:`load_matrix`) taken ``steps`` times; ``()`` for a one-step method.

    Parameters
    ----------
    Omega, dt, xi{pnames} : array_like
        As for :func:`amplification`.
    """
    if unknown:
        _checks.unknown_keywords(_SPEC, "startup_matrices", unknown)
    return _step.startup_matrices(_SPEC, Omega, dt, xi, ({pcall}))
'''

_DIFFERENCE = '''def difference_form(Omega, dt, *, xi=0.0{kw}, **unknown):
    """``(A_d, B_d) = (T A T**-1, T B)``: A and B (eqs. 10-11) on the states {dstates}.

    {dwhy}

    Parameters
    ----------
    Omega, dt, xi{pnames} : array_like
        As for :func:`amplification`.

    Returns
    -------
    tuple of ndarray
        ``A_d`` and ``B_d``, shapes as :func:`amplification` and :func:`load_matrix`.
    """
    if unknown:
        _checks.unknown_keywords(_SPEC, "difference_form", unknown)
    return _step.difference_form(_SPEC, Omega, dt, xi, ({pcall}))
'''

_DIFFERENCE_WHY = (
    "Each history state ``x_k`` is replaced by the k-th backward difference of ``x`` over\n"
    "    ``dt**k`` (``u_1`` by ``(u - u_1)/dt``, ``u_2`` by ``(u - 2 u_1 + u_2)/dt**2``); ``u``, ``v``,\n"
    "    ``a`` stay. Similar to A (the same eigenvalues, the same transfer function of ``u``), each\n"
    "    entry derived exactly and rounded once; the eigenvalues near 1 are well conditioned here,\n"
    "    while in ``STATES`` a step that reads only earlier displacements has its principal pair\n"
    "    as the near-double root of a companion block (Houbolt at ``Omega = 2e-5``: 8e-13 from\n"
    "    rounding A, 5e-11 from ``numpy.linalg.eigvals``; here 7e-16): eigenvalues and transfer\n"
    "    functions at small ``Omega`` are computed from this form."
)
_DIFFERENCE_NONE = "The method has no history states: ``T`` is the identity and this is ``(A, B)``."


_INTEGRATE = '''def integrate(omega, dt, n_steps, force, *, u0=0.0, v0=0.0, xi=0.0{kw}, out=None, **unknown):
    """Advance ``y_{{n+1}} = A y_n + B r_n`` (eq. 10) from ``t = 0``, ``y_0 = {y0}``.
{y0doc}
    Parameters
    ----------
    omega : float or array_like, shape (n_modes,)
        Natural frequency (rad/s), finite, >= 0: one oscillator, or one per mode.
    dt : float
        Step size (s), finite, > 0.
    n_steps : int
        Number of steps, >= 0.
    force : callable or array_like
        Force per unit mass (m/s**2). A callable ``f(t)`` takes an array of
        times (s) and returns that shape (the same load on every mode) or that
        shape plus a trailing modes axis; it is called once, on the distinct
        sample times ({at_samples}, shared between neighbouring steps).
        Or samples, shape ``(n_steps, {nS})``, or ``(n_steps, {nS}, n_modes)``
        (one load per mode). A complex force gives complex ``u``, ``v``.
    u0, v0 : float or array_like, shape (n_modes,), optional
        Initial displacement (m) and velocity (m/s), eqs. (5)-(6); default 0.
    xi : float or array_like, shape (n_modes,), optional
        Damping ratio, >= 0 (default 0).
{pdoc_int}    out : tuple (t, u, v) of float64 arrays, optional
        C-contiguous arrays of the result's shapes to write into.

    Returns
    -------
    t : ndarray, shape (n_steps + 1,)
        ``t_n = n * dt`` (s).
    u, v : ndarray, shape (n_steps + 1,) for a float omega, (n_steps + 1, n_modes) otherwise
        Displacement (m) and velocity (m/s).

    Raises
    ------
    ValueError, TypeError
        Bad input, naming the parameter (``dt``, ``omega``, ``n_steps``, ``force``,
        ``u0``, ``v0``, ``xi``{pnames_quoted}), or a parameter outside its range; an
        unknown keyword (TypeError); a solution that overflows (an unstable step, or
        a force too large for float64).
    """
    if unknown:
        _checks.unknown_keywords(_SPEC, "integrate", unknown)
    return _step.integrate(_SPEC, omega, dt, n_steps, force, u0, v0, xi, ({pcall}), out)
'''

_TRANSFER = '''def transfer_ratio(eps, Omega{kw_pos}, **unknown):
    """``|H_u| / |H_u*|``, eqs. (25)-(27), undamped: the numerical over the exact transfer function.
{tr_note}
    Parameters
    ----------
    eps : array_like
        ``nu / omega``, forcing over natural frequency, finite.
    Omega : array_like
        ``omega * dt``, finite, > 0 (broadcast with ``eps``; one value in the paper's figures).
{pdoc}
    Returns
    -------
    ndarray, shape ``broadcast(eps, Omega{pshape})``
        The ratio (dimensionless): 0 at ``eps = 1``, a vertical asymptote at the
        spurious resonance (:func:`resonance_eps`).

    Raises
    ------
    ValueError, TypeError
        Bad input or a parameter outside its range, naming it; ``eps`` exactly at
        the spurious resonance; an unknown keyword (TypeError).
    """
    if unknown:
        _checks.unknown_keywords(_SPEC, "transfer_ratio", unknown)
    return _frequency.transfer_ratio(_SPEC, eps, Omega, ({pcall}))
'''

_RESONANCE = '''def resonance_eps(Omega{kw_pos}, **unknown):
    """``eps`` of the spurious resonance, {eqE}: {eps_how}.

    Parameters
    ----------
    Omega : array_like
        ``omega * dt``, finite, > 0.
{pdoc}
    Returns
    -------
    ndarray, shape ``broadcast(Omega{pshape})``
        ``eps = nu / omega`` where ``|H_u| / |H_u*|`` has its vertical asymptote
        {eps_range}.

    Raises
    ------
    ValueError, TypeError
        Bad input or a parameter outside its range, naming it; an ``Omega`` where
        the resonance polynomial has real roots (no spurious resonance); an
        unknown keyword (TypeError).
    """
    if unknown:
        _checks.unknown_keywords(_SPEC, "resonance_eps", unknown)
    return _frequency.resonance_eps(_SPEC, Omega, ({pcall}))
'''

_EPS_CLOSED = ("``atan2(b, a) / Omega``, principal value", "(``-pi < atan2 <= pi``, as in the paper)")
_EPS_NUMERIC = (
    "``arg(x) / Omega``, x the principal root of A",
    "(``x`` is the eigenvalue of A at ``xi = 0`` with positive imaginary part, the\n"
    "        one that tends to ``exp(i Omega)`` as ``Omega -> 0``, from ``numpy.linalg.eigvals``:\n"
    "        ``0 < arg(x) < pi``, absolute accuracy about ``1e-16 / Omega``; {why})",
)


_SAMPLES = '''def samples(*{kw}, **unknown):
    """The forcing sample times within a step, fractions of ``dt``, at these parameters.

    ``{samples_expr}``; ``SAMPLES`` holds them at the defaults. :func:`integrate`
    evaluates a callable force at ``t_n + c * dt`` with these ``c``, and the columns of
    :func:`load_matrix` and the samples of :func:`transfer_ratio` are these, for the
    parameters passed to them; a force given as samples keeps the shape
    ``(n_steps, len(SAMPLES))``.

    Parameters
    ----------
{pdoc_int}
    Returns
    -------
    tuple of float, length ``len(SAMPLES)``
        The fractions, each in [0, 1] (parameters in their ranges).

    Raises
    ------
    ValueError, TypeError
        A parameter not a finite number or outside its range, naming it; an unknown
        keyword (TypeError).
    """
    if unknown:
        _checks.unknown_keywords(_SPEC, "samples", unknown)
    return _step.samples(_SPEC, ({pcall}))
'''
