"""Which method and which step for a structure and a load: the paper's analysis turned into a decision.

:func:`advise` finds, for every registered method (``postint_kernels.METHODS``,
any number of states), the largest step ``dt`` such that for every mode and
every load frequency in the bands the response error stays within ``tol``;
it reports the step, its cost and what binds it, and recommends the cheapest
method per simulated second. ``python -m postint.advise`` does the same from
the command line.

The response error bound
------------------------
For a mode ``omega`` (damping ratio ``xi``) and a load frequency ``nu`` the bound is

    e(omega, nu) = |H_u / H_u* - 1|  +  max_{0 < t <= duration} |lambda**(t/dt) - exp(s t)|

- the first term is the steady-state error of eq. (27), damped, amplitude and
  phase together: ``H_u`` is the scheme's transfer function (eqs. 25-26),
  ``(z I - A)^-1 B s`` at ``z = exp(i nu dt)``, evaluated from the kernels' A and B,
  ``H_u* = 1/(omega**2 - nu**2 + 2 i xi omega nu)``;
- the second is the free vibration's phase and amplitude drift over the
  duration: ``lambda`` the principal root of A (the eigenvalue nearest the exact
  ``exp(s dt)``, ``s = omega (-xi + i sqrt(1 - xi**2))``), relative to the free
  vibration's initial amplitude.

A load switched on at rest excites both: the response is the steady state plus
a free vibration whose amplitude is of the steady state's order, so the bound
holds, relative to the response's peak, for harmonic loads and (per harmonic,
relative to the sum of the harmonics' peaks) for multi-harmonic ones. The
advised ``dt`` is the largest with ``max e <= tol`` over the bands, with every
smaller step also meeting it; ``binding`` names the part that fails first above
it: ``"steady"``, ``"transient"``, or one of the two hard limits below.

Stability and the spurious resonance
------------------------------------
- Stability: every mode's spectral radius of A at its own Omega and damping
  must be <= 1 (numerically, from ``amplification``). This is more robust than
  the records' ``stability_limit``: that is undamped (damping can shrink an
  explicit method's region) and ``null`` for a family whose limit depends on its
  parameters (``newmark``); the result reports it beside the search's
  ``Omega_max`` (read by :mod:`postint.numeric.method_facts`), and the tests
  check that the spectral radius flips where it says.
- Spurious resonance: the numerical natural frequency of a mode,
  ``arg(lambda)/dt`` (``= eps(Omega) omega`` of eqs. 30-31 when undamped), is where
  the numerical response peaks. A step that puts it inside the load band is
  refused -- for a mode whose exact resonance is *not* there. When the mode's
  own resonance is in the load band (``|nu - omega| <= xi omega`` for some load
  frequency, the half-power band of the damped resonance), the numerical peak
  in the band is that physical resonance reproduced, slightly shifted; it cannot
  be refused (every step has it), and the steady-state error at the peak,
  ``~ |1 - eps| / xi``, judges the shift instead: it must be a ``tol`` fraction of
  the resonance's width. Undamped, such a mode's response is unbounded and no
  relative error exists: :func:`advise` says so, naming ``xi``. For the other
  modes the refusal and the steady-state error agree: when a numerical
  resonance enters the band the steady-state error there is at least 1 > tol.

How the bands are searched
--------------------------
A peak of the transfer function sits where ``exp(i nu dt)`` comes nearest a root
of A, i.e. at ``nu = (arg(lambda) + 2 pi k)/dt``: the resonance condition solved
for every root (principal and spurious, so any number of states). Each mode's
load frequencies are a grid over the band plus these points and points at
fixed multiples of the peak's half-width ``-log|lambda|/dt`` around them; the
largest is refined between its neighbours. A band of modes is a geometric grid
(8 per octave) plus, at each step, the modes where the bound peaks: the load
band's edges, the modes whose numerical resonance sits on an edge (solved by
fixed-point iteration) and the first modes outside the resonant zone; at the
advised step the worst mode is refined between its neighbours too. No narrow
peak can slip between grid points, since the points are where the peaks are.

How tight the bound is
----------------------
Each part is reached on its own: where the steady state binds, the simulated
response at the worst mode and load is the bound; where the transient binds,
the worst mode's simulated free vibration is. Their sum is a bound, not an
estimate, for a response from rest: the two parts peak at different times, and
for a mode well above the load the switch-on transient and the steady state
are of equal size, so the transient's drift is half the response's peak error.
The simulated response error is then about half the tolerance at the advised
step, and a second-order method reaches it only at about 1.4 times the step.
"""

from postint.advise.advice import NoStepError, advise

__all__ = ["advise", "NoStepError"]
