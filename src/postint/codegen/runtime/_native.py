"""The C accelerator: each method's ``<method>.c`` compiled on first use, loaded with ctypes.

The shared library is cached per user (``$POSTINT_KERNELS_CACHE``, else
``$XDG_CACHE_HOME/postint_kernels`` or ``~/.cache/postint_kernels``; a temporary
folder when that is not writable) under a name keyed by the sha256 of the
sources and the compile command, written by an atomic rename so concurrent
first uses are safe. Flags: ``-O3 -shared -fPIC -ffp-contract=off``, no
``-ffast-math`` and no ``-march=native``: the results are bitwise those of the
numpy fallback, on any machine.

Without a working C compiler (``$CC``, else ``gcc``, else ``cc``) the kernels fall
back to numpy, with one ``RuntimeWarning``. ``POSTINT_KERNELS_BACKEND=numpy``
selects the fallback without a warning (tests use it to compare both).
"""

from __future__ import annotations

import os
import sys

# only os and sys at import: the package must import fast; the rest is loaded on first use
FLAGS = ("-O3", "-shared", "-fPIC", "-ffp-contract=off")
_HERE = os.path.dirname(os.path.abspath(__file__))
_LOCK = None
_LIBS: dict = {}
_WARNED: list = []


# os.environ.get costs about 2 us (it encodes the key and decodes the value) and the
# backend is read on every call: look the encoded key up in os.environ's own store
# (what os.environ.get reads, so monkeypatch.setenv and os.environ[...] = ... count)
_ENV_KEY = "POSTINT_KERNELS_BACKEND"
try:
    _ENV_DATA, _ENV_RAW = os.environ._data, os.environ.encodekey(_ENV_KEY)
except AttributeError:  # an os.environ without them: the public (slower) lookup
    _ENV_DATA, _ENV_RAW = None, None


def backend() -> str:
    """``"c"`` when the accelerator is in use (or will be tried), ``"numpy"`` when forced off."""
    if _ENV_DATA is not None:
        raw = _ENV_DATA.get(_ENV_RAW)
        if raw is None:
            return "c"
    return "numpy" if os.environ.get(_ENV_KEY, "").strip().lower() == "numpy" else "c"


def _compiler():
    import shutil

    for cand in (os.environ.get("CC", "").strip(), "gcc", "cc"):
        if cand:
            path = shutil.which(cand.split()[0])
            if path:
                return path
    return None


def _writable(folder: str) -> bool:
    try:
        os.makedirs(folder, exist_ok=True)
    except OSError:
        return False
    return os.access(folder, os.W_OK | os.X_OK)


def cache_dir() -> str:
    """Where the compiled libraries go (created if needed)."""
    import tempfile

    env = os.environ.get("POSTINT_KERNELS_CACHE")
    if env:
        cands = [env]
    else:
        base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
        cands = [os.path.join(base, "postint_kernels")]
    uid = os.getuid() if hasattr(os, "getuid") else os.getpid()
    cands.append(os.path.join(tempfile.gettempdir(), f"postint_kernels-{uid}"))
    for c in cands:
        if _writable(c):
            return c
    raise OSError("postint_kernels: no writable cache folder for the compiled kernels")


def _warn(msg: str) -> None:
    import warnings

    if not _WARNED:
        _WARNED.append(msg)
        warnings.warn(f"postint_kernels: {msg}; using the (much slower) numpy fallback", RuntimeWarning, stacklevel=4)


def _build(name: str):
    import ctypes
    import hashlib
    import platform
    import subprocess
    import tempfile

    cc = _compiler()
    if cc is None:
        _warn("no C compiler found (set CC, or install gcc)")
        return None
    sources = [os.path.join(_HERE, f"{name}.c"), os.path.join(_HERE, "_runtime.c")]
    h = hashlib.sha256()
    for part in (cc, " ".join(FLAGS), sys.platform, platform.machine()):
        h.update(part.encode() + b"\0")
    for src in sources:
        with open(src, "rb") as fh:
            h.update(fh.read())
    try:
        folder = cache_dir()
    except OSError as exc:
        _warn(str(exc))
        return None
    lib = os.path.join(folder, f"{name}-{h.hexdigest()[:20]}.so")
    if not os.path.exists(lib):
        fd, tmp = tempfile.mkstemp(dir=folder, prefix=f".{name}-", suffix=".so")
        os.close(fd)
        cmd = [cc, *FLAGS, "-o", tmp, sources[0], "-lm"]
        try:
            proc = subprocess.run(cmd, capture_output=True, text=True, check=False)
            if proc.returncode != 0:
                _warn(f"compiling {name}.c failed ({' '.join(cmd)}): {proc.stderr.strip()[:400]}")
                return None
            os.replace(tmp, lib)  # atomic: a concurrent build writes the same bytes
        finally:
            if os.path.exists(tmp):
                os.unlink(tmp)
    try:
        so = ctypes.CDLL(lib)
    except OSError as exc:
        _warn(f"loading {lib} failed: {exc}")
        return None
    return _declare(so, name)


def _declare(so, name: str):
    for which in ("A", "B"):
        fn = getattr(so, f"postint_{name}_{which}")
        fn.restype = None  # argtypes: bind(), which knows the number of parameters
    return so


def library(name: str):
    """The loaded library of method ``name``, or None (numpy fallback)."""
    global _LOCK
    if backend() == "numpy":
        return None
    lib = _LIBS.get(name, False)
    if lib is not False:
        return lib
    if _LOCK is None:
        import threading

        _LOCK = threading.Lock()
    with _LOCK:
        if name not in _LIBS:
            _LIBS[name] = _build(name)
        return _LIBS[name]


_FROM_BUFFER = None


def ptr(a) -> int:
    """Address of a C-contiguous numpy array's data.

    ``a.ctypes.data`` builds a helper object (about 3 us); a ctypes view of the
    array's buffer gives the same address in a quarter of that. Read-only,
    empty or non-contiguous arrays have no such view: ``a.ctypes.data`` then.
    """
    global _FROM_BUFFER
    if _FROM_BUFFER is None:
        import ctypes

        _FROM_BUFFER = (ctypes.c_char.from_buffer, ctypes.addressof)
    try:
        return _FROM_BUFFER[1](_FROM_BUFFER[0](a))
    except (TypeError, ValueError, BufferError):
        return a.ctypes.data


class Functions:
    """A method's C entry points with their ctypes signatures (see :func:`bind`)."""

    __slots__ = ("A", "B", "A1", "B1", "integrate1", "integrate_modes", "times")


def bind(so, name: str, n_params: int, n_states: int = 2, varying: bool = False) -> Functions:
    """The entry points of method ``name`` in ``so`` (from :func:`library`), with
    ``argtypes`` and ``restype`` declared once: ctypes then converts Python floats
    and ints directly, instead of every call building ``c_long``/``c_void_p`` objects.
    A method of three or more states takes the initial states after ``u, v`` as one array:
    ``integrate1`` the N - 2 values after ``u0, v0``, ``integrate_modes`` an (N - 2) x M array,
    carried in place. ``varying``:
    the sample fractions depend on the parameters, and ``times`` takes the block's
    positions (``tnum``, ``tden``) before its output."""
    import ctypes

    P, L, I, D = ctypes.c_void_p, ctypes.c_long, ctypes.c_int, ctypes.c_double
    fns = Functions()
    k = 3 + n_params  # Omega, dt, xi, params
    for which in ("A", "B"):
        loop = getattr(so, f"postint_{name}_{which}")
        loop.argtypes = [L] + [P] * k + [P]
        loop.restype = None
        one = getattr(so, f"postint_{name}_{which}1")
        one.argtypes = [D] * k + [P]
        one.restype = I
        setattr(fns, which, loop)
        setattr(fns, which + "1", one)
    extra = 1 if n_states > 2 else 0  # the states after u, v: one array
    fn = getattr(so, f"postint_{name}_integrate1")
    fn.argtypes = [L, D, D, D] + [D] * n_params + [P, L, I, D, D] + [P] * extra + [P, P, P]
    fn.restype = I
    fns.integrate1 = fn
    fn = getattr(so, f"postint_{name}_integrate_modes")
    fn.argtypes = [L, L, P, D, P] + [D] * n_params + [P, L, I, I, P, P, P] + [P] * extra
    fn.restype = I
    fns.integrate_modes = fn
    fn = getattr(so, f"postint_{name}_times")
    fn.argtypes = [L, D, P, P, P] if varying else [L, D, P]
    fn.restype = None
    fns.times = fn
    return fns
