"""The advice's inputs, checked: the methods, the bands, the damping, the duration and the tolerance.

Every bad value raises ``ValueError`` or ``TypeError`` whose message names the
argument (``modes``, ``load``, ``tol``, ``duration``, ``xi``, ``rayleigh``, ``methods``).
"""

from __future__ import annotations

import importlib
import math
import numbers
from dataclasses import dataclass, field
from types import ModuleType

import numpy as np

from postint.numeric import method_facts


# ------------------------------------------------------------------ methods


@dataclass(frozen=True)
class Method:
    """A registered kernel module with the parameter values it runs with."""

    name: str
    params: dict
    module: ModuleType
    record: dict | None = field(default=None, compare=False, repr=False)

    @property
    def label(self) -> str:
        """``name``, or ``name(k=v, ...)`` with the parameters given."""
        if not self.params:
            return self.name
        return f"{self.name}(" + ", ".join(f"{k}={v:g}" for k, v in sorted(self.params.items())) + ")"

    @property
    def samples(self) -> tuple[float, ...]:
        return tuple(float(c) for c in self.module.SAMPLES)

    @property
    def new_samples_per_step(self) -> int:
        """Force evaluations per step: a sample at the step's end is the next step's start."""
        s = self.samples
        return len(s) - (1 if (0.0 in s and 1.0 in s) else 0)

    @property
    def order(self) -> int | None:
        """The order of accuracy at these parameters, from the derived record (None without one)."""
        if self.record is None or self.record.get("order") is None:
            return None
        return method_facts.order(self.record, self.params)

    @property
    def stability_limit(self) -> float | None:
        """The record's undamped stability limit Omega* at these parameters (inf: unconditionally stable;
        None without a record or a number). The search itself tests the spectral radius of A."""
        if self.record is None:
            return None
        return method_facts.stability_limit(self.record, self.params)

    def amplification(self, Omega, dt, xi):
        return self.module.amplification(Omega, dt, xi=xi, **self.params)

    def load_matrix(self, Omega, dt, xi):
        return self.module.load_matrix(Omega, dt, xi=xi, **self.params)

    def difference_form(self, Omega, dt, xi):
        """``(A, B)`` in the kernel's difference form (history states as backward differences):
        similar to A, B, and the one whose eigenvalues near 1 are well conditioned; A and B
        themselves for a module without one (written by hand)."""
        form = getattr(self.module, "difference_form", None)
        if form is None:
            return self.amplification(Omega, dt, xi), self.load_matrix(Omega, dt, xi)
        return form(Omega, dt, xi=xi, **self.params)

    def integrate(self, omega, dt, n_steps, force, *, u0=0.0, v0=0.0, xi=0.0):
        return self.module.integrate(omega, dt, n_steps, force, u0=u0, v0=v0, xi=xi, **self.params)


def registered() -> tuple[str, ...]:
    """The registered methods, ``postint_kernels.METHODS``."""
    import postint_kernels

    return tuple(postint_kernels.METHODS)


def _record(name: str) -> dict | None:
    return method_facts.record(name) if method_facts.known(name) else None


def parse_method_text(text: str):
    """``"name"``, ``"name(k=v, ...)"`` or ``"name:k=v,..."`` -> ``(name, {k: float})`` (the command line's form)."""
    text = text.strip()
    params = ""
    if text.endswith(")") and "(" in text:
        text, params = text[:-1].split("(", 1)
    elif ":" in text:
        text, params = text.split(":", 1)
    out = {}
    for item in filter(None, (p.strip() for p in params.split(","))):
        if "=" not in item:
            raise ValueError(f"methods: parameter {item!r} of {text!r} must be written key=value")
        k, v = item.split("=", 1)
        try:
            out[k.strip()] = float(v)
        except ValueError:
            raise ValueError(f"methods: parameter {k.strip()!r} of {text!r} must be a number, got {v!r}") from None
    return text.strip(), out


def methods_from(spec) -> list[Method]:
    """The methods to consider: ``None`` (all registered, defaults) or a list of ``"name"`` / ``("name", {params})``."""
    names = registered()
    if spec is None:
        spec = list(names)
    if isinstance(spec, (str, tuple)) and not (isinstance(spec, tuple) and len(spec) == 2 and isinstance(spec[1], dict)):
        spec = [spec] if isinstance(spec, str) else list(spec)
    elif isinstance(spec, tuple):
        spec = [spec]
    try:
        items = list(spec)
    except TypeError:
        raise TypeError(f"methods must be a list of names or (name, params) pairs, got {type(spec).__name__}") from None
    if not items:
        raise ValueError("methods is empty: give at least one registered method (default: all)")
    out, seen = [], set()
    for item in items:
        if isinstance(item, str):
            name, params = parse_method_text(item)
        elif isinstance(item, (tuple, list)) and len(item) == 2 and isinstance(item[0], str) and isinstance(item[1], dict):
            name, params = item[0], dict(item[1])
        else:
            raise TypeError(f"methods: each entry is a name or a (name, {{params}}) pair, got {item!r}")
        if name not in names:
            raise ValueError(f"methods: unknown method {name!r}; registered: {', '.join(names)}")
        module = importlib.import_module(f"postint_kernels.{name}")
        allowed = dict(getattr(module, "PARAMS", {}))
        for rp in (_record(name) or {}).get("reparametrisations", []):  # e.g. generalized-alpha's rho_inf
            allowed.update({q["name"]: q["default"] for q in rp["parameters"]})
        for k, v in params.items():
            if k not in allowed:
                have = ", ".join(allowed) or "none"
                raise ValueError(f"methods: {name} has no parameter {k!r} (its parameters: {have})")
            if isinstance(v, bool) or not isinstance(v, numbers.Real) or not math.isfinite(v):
                raise TypeError(f"methods: parameter {k!r} of {name} must be a finite real number, got {v!r}")
        m = Method(name=name, params={k: float(v) for k, v in params.items()}, module=module, record=_record(name))
        try:  # the kernel checks its parameters' ranges
            np.asarray(m.amplification(np.array([0.1]), 1.0, np.array([0.0])))
        except (ValueError, TypeError) as exc:
            raise type(exc)(f"methods: {m.label}: {exc}") from None
        if m.label in seen:
            raise ValueError(f"methods: {m.label} is listed twice")
        seen.add(m.label)
        out.append(m)
    return out


# ------------------------------------------------------------------ the problem


@dataclass(frozen=True)
class Problem:
    """What the advice is for (frequencies in rad/s, times in s).

    ``omega`` are the modes: a structure's (``band is None``), or the grid over
    a band of natural frequencies (``band = (low, high)``, every frequency in it
    counts; the search adds the modes where the error peaks).
    """

    omega: np.ndarray
    band: tuple[float, float] | None
    load: tuple[float, float]
    tol: float
    duration: float
    xi: float
    rayleigh: tuple[float, float] | None

    def damping(self, omega) -> np.ndarray:
        """The damping ratio of modes ``omega``: ``xi``, or ``a0/(2 omega) + a1 omega/2`` (Rayleigh)."""
        omega = np.asarray(omega, dtype=float)
        if self.rayleigh is None:
            return np.full(omega.shape, self.xi)
        a0, a1 = self.rayleigh
        return a0 / (2.0 * omega) + a1 * omega / 2.0

    def describe(self) -> dict:
        """The inputs as JSON-able numbers."""
        out = {"load": list(self.load), "tol": self.tol, "duration": self.duration}
        if self.band is not None:
            out["modes"] = list(self.band)
        else:
            out["modes"] = {"omega": [float(w) for w in self.omega]}
        if self.rayleigh is not None:
            out["rayleigh"] = list(self.rayleigh)
        else:
            out["xi"] = self.xi
        return out


#: modes per octave of the grid over a band of natural frequencies
BAND_GRID_PER_OCTAVE = 8


def _real(name: str, x) -> float:
    if isinstance(x, bool) or not isinstance(x, numbers.Real):
        raise TypeError(f"{name} must be a real number, got {x!r}")
    x = float(x)
    if not math.isfinite(x):
        raise ValueError(f"{name} must be finite, got {x!r}")
    return x


def band(name: str, value, *, low_min: float, unit: str = "rad/s") -> tuple[float, float]:
    """A ``(low, high)`` band, checked: two finite numbers, ``low_min <= low < high``."""
    try:
        items = list(value)
    except TypeError:
        raise TypeError(f"{name} must be a (low, high) band in {unit}, got {value!r}") from None
    if len(items) == 0:
        raise ValueError(f"{name} is empty: give a (low, high) band in {unit}")
    if len(items) != 2:
        raise ValueError(f"{name} must be a (low, high) band in {unit}, got {len(items)} values")
    lo, hi = (_real(f"{name} {w}", v) for w, v in zip(("low", "high"), items))
    if lo > hi:
        raise ValueError(f"{name} band ({lo:g}, {hi:g}) is inverted: low must be below high")
    if lo == hi:
        raise ValueError(f"{name} band ({lo:g}, {hi:g}) is empty: low must be below high")
    if lo < low_min or (low_min == 0.0 and lo < 0) or (low_min > 0 and lo <= 0):
        bound = "> 0" if low_min > 0 else ">= 0"
        raise ValueError(f"{name} band ({lo:g}, {hi:g}): low must be {bound} {unit}")
    return lo, hi


def problem(*, modes, load, tol, duration, xi=0.0, rayleigh=None) -> Problem:
    """Check the inputs of :func:`postint.advise.advise` and build the problem."""
    tol = _real("tol", tol)
    if not 0.0 < tol < 1.0:
        raise ValueError(f"tol must be > 0 and < 1 (a relative error), got {tol!r}")
    duration = _real("duration", duration)
    if duration <= 0.0:
        raise ValueError(f"duration must be > 0 (s), got {duration!r}")
    xi = _real("xi", xi)
    if xi < 0.0:
        raise ValueError(f"xi must be >= 0 (a damping ratio), got {xi!r}")
    if rayleigh is not None:
        if xi != 0.0:
            raise ValueError("give either xi or rayleigh, not both")
        try:
            a0, a1 = rayleigh
        except (TypeError, ValueError):
            raise TypeError(f"rayleigh must be a pair (a0, a1), got {rayleigh!r}") from None
        a0, a1 = _real("rayleigh a0", a0), _real("rayleigh a1", a1)
        if a0 < 0 or a1 < 0:
            raise ValueError(f"rayleigh coefficients must be >= 0, got ({a0!r}, {a1!r})")
        rayleigh = (a0, a1)
    ld = band("load", load, low_min=0.0)
    if isinstance(modes, (tuple, list)) and len(modes) == 3:
        omega = _structure_modes(modes, rayleigh)
        return Problem(omega=omega, band=None, load=ld, tol=tol, duration=duration, xi=xi, rayleigh=rayleigh)
    mb = band("modes", modes, low_min=np.finfo(float).tiny)
    octaves = math.log2(mb[1] / mb[0])
    grid = np.geomspace(mb[0], mb[1], max(int(math.ceil(octaves * BAND_GRID_PER_OCTAVE)) + 1, 9))
    return Problem(omega=grid, band=mb, load=ld, tol=tol, duration=duration, xi=xi, rayleigh=rayleigh)


def _structure_modes(value, rayleigh):
    """``(M, K, cutoff)`` -> the natural frequencies up to the cut-off (rigid-body modes left out)."""
    from postint.numeric import mdof

    M, K, cutoff = value
    if isinstance(cutoff, bool) or not isinstance(cutoff, numbers.Real) or math.isnan(cutoff):
        raise TypeError(f"modes cutoff must be a real number (rad/s; inf for every mode), got {cutoff!r}")
    cutoff = float(cutoff)
    if cutoff <= 0:
        raise ValueError(f"modes cutoff must be > 0 (rad/s; inf for every mode), got {cutoff!r}")
    try:
        md = mdof.modal_decomposition(M, K, rayleigh=rayleigh)
    except (ValueError, TypeError) as exc:
        raise type(exc)(f"modes: {exc}") from None
    keep = (md.omega > 0) & (md.omega <= cutoff)
    if not np.any(keep):
        raise ValueError(
            f"modes: no elastic mode of (M, K) at or below cutoff = {cutoff:g} rad/s "
            f"(lowest {float(md.omega[md.omega > 0].min()) if np.any(md.omega > 0) else float('nan'):g} rad/s)"
        )
    # their damping ratios are Problem.damping's Rayleigh formula, the one modal_decomposition uses
    return md.omega[keep].astype(float)


def problem_of(described: dict) -> Problem:
    """The problem back from :meth:`Problem.describe` (a result's ``"inputs"``)."""
    damping = {"xi": described["xi"]} if "xi" in described else {"rayleigh": tuple(described["rayleigh"])}
    modes = described["modes"]
    if not isinstance(modes, dict):
        return problem(modes=tuple(modes), load=tuple(described["load"]), tol=described["tol"],
                       duration=described["duration"], **damping)
    p = problem(modes=(1.0, 2.0), load=tuple(described["load"]), tol=described["tol"],
                duration=described["duration"], **damping)
    return Problem(omega=np.asarray(modes["omega"], dtype=float), band=None, load=p.load, tol=p.tol,
                   duration=p.duration, xi=p.xi, rayleigh=p.rayleigh)
