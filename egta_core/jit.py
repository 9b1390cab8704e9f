"""Compiled loops where they pay: numba's ``njit``, loaded only when compiling is worth its one-off cost.

egtakit's compiled code (the transport kernel, Lemke–Howson's pivoting, vertex enumeration's walk, the
pure-profile scorer) is written so the same function also runs as plain Python. :func:`njit` marks such
a function a :class:`Kernel`: it runs as plain Python until compiled code is switched on in the process,
then as numba's compiled function. Both give the same answers to rounding: usually bit for bit, but
compiled loops may round differently (vertex enumeration has differed by 3e-15), so tests compare
them to within 1e-12.

Why not always compile: importing numba and loading its first compiled function costs about a second
(numba's own modules, its compiler's target set-up, scipy's BLAS bindings), far more than a one-off
``egta solve`` of a small game takes in plain Python (Lemke–Howson on 8x8: under a millisecond).
Compiled code is switched on (:func:`activate`) when

- a caller asks for it: a simulator that runs the kernel at every step (the transport domain does
  this), a solver on a game big enough that the plain loop would take longer than loading numba
  (``vertex-enumeration`` above :data:`~egtakit_solvers.vertex_enumeration.COMPILE_ABOVE` profiles),
  a benchmark, or user code calling :func:`activate`;
- numba is already imported in the process (someone else paid for it);
- the plain calls of all kernels have taken :data:`PLAIN_SECONDS` in all (ski rental: a process that
  keeps calling kernels never spends more than about twice what the better choice would have cost).

:data:`COMPILED` says whether compiled code is available at all (numba installed and not disabled).
``EGTA_NO_NUMBA=1`` keeps everything plain (to compare the two, or where numba's cache cannot be
written).
"""

from __future__ import annotations

import contextlib
import importlib.util
import os
import sys
import threading
import time
from collections.abc import Callable, Iterator
from typing import Any


def _numba_installed() -> bool:
    """Whether numba can be found (without importing it) and ``EGTA_NO_NUMBA`` does not disable it."""
    if os.environ.get("EGTA_NO_NUMBA", "").strip() in ("1", "true", "yes"):
        return False
    try:
        return importlib.util.find_spec("numba") is not None
    except (ImportError, ValueError):  # a finder that refuses it: as if not installed
        return False


#: Whether compiled code is available: numba is installed and ``EGTA_NO_NUMBA`` does not disable it
#: (numba itself is imported only by :func:`activate`).
COMPILED = _numba_installed()

#: Seconds of plain-Python kernel calls after which compiled code is switched on for the rest of the
#: process (about what loading numba and its first compiled function costs).
PLAIN_SECONDS = 1.0

_kernels: list[Kernel] = []
_active = False
_plain_seconds = 0.0
#: per thread: how deep inside plain kernel calls it is (only the outermost call is timed)
_calls = threading.local()


class Kernel:
    """A function that runs as plain Python until :func:`activate`, then compiled by numba.

    Calling it runs the compiled function once compiled code is on, else the plain one (and counts its
    time toward :data:`PLAIN_SECONDS`). ``py_func`` is the plain function, as on a numba dispatcher.
    """

    def __init__(self, function: Callable[..., Any], options: dict[str, Any], signatures: tuple[Any, ...] = ()) -> None:
        self.py_func = function
        self.options = options
        self.signatures = signatures
        self.compiled: Callable[..., Any] | None = None
        self.__name__ = function.__name__
        self.__qualname__ = function.__qualname__
        self.__module__ = function.__module__
        self.__doc__ = function.__doc__
        self.__wrapped__ = function

    def __call__(self, *args: Any) -> Any:
        global _plain_seconds
        if self.compiled is not None:
            return self.compiled(*args)
        if getattr(_calls, "inside", False):  # called by a plain kernel: the outermost call is timed
            return self.py_func(*args)
        if COMPILED and ("numba" in sys.modules or _plain_seconds >= PLAIN_SECONDS) and activate():
            assert self.compiled is not None
            return self.compiled(*args)
        _calls.inside = True
        start = time.perf_counter()
        try:
            return self.py_func(*args)
        finally:
            _calls.inside = False
            _plain_seconds += time.perf_counter() - start

    def __repr__(self) -> str:
        state = "compiled" if self.compiled is not None else "plain"
        return f"<Kernel {self.__module__}.{self.__qualname__} ({state})>"


def njit(*args: Any, **options: Any) -> Any:
    """Mark a function as a kernel: ``@njit``, or ``@njit(...)`` with numba's arguments (options such as
    ``cache=True``, or a signature), which are handed to numba's ``njit`` when it compiles.

    Once compiled code is on (:func:`activate`), the function is compiled by numba directly.
    """
    if len(args) == 1 and callable(args[0]) and not options:
        return njit()(args[0])

    def wrap(function: Callable[..., Any]) -> Any:
        if _active:
            return _compile(function, args, options)
        kernel = Kernel(function, options, args)
        _kernels.append(kernel)
        return kernel

    return wrap


_cache_warned = False

#: Seconds switching compiled code on may take in a fresh process: importing numba, its target set-up
#: and loading (or compiling) the kernels a solver calls first (3.1 s measured on a fresh install).
COMPILE_SECONDS = 3.0


class _Hold(threading.local):
    depth = 0


_held = _Hold()


@contextlib.contextmanager
def held() -> Iterator[None]:
    """Keep compiled code off inside the block (this thread): :func:`activate` returns False.

    :func:`egta_core.solving.run_solver` holds it when a time limit is shorter than
    :data:`COMPILE_SECONDS` and compiled code is not on yet: a solve that must finish in 0.05 s runs
    plain rather than spend 3 s compiling first. :func:`is_held` lets a solver say so in a note.
    """
    _held.depth += 1
    try:
        yield
    finally:
        _held.depth -= 1


def is_held() -> bool:
    """Whether compiled code is being kept off here (:func:`held`)."""
    return _held.depth > 0


def would_compile() -> bool:
    """Whether switching compiled code on now could cost :data:`COMPILE_SECONDS` (numba present, not yet on)."""
    return COMPILED and not _active


def _compile(function: Callable[..., Any], args: tuple, options: dict[str, Any], numba: Any = None) -> Any:
    """numba's ``njit`` of ``function``; uncached, with one warning, where numba cannot write its cache.

    A read-only install with no writable home has no cache locator, and ``njit(cache=True)`` raises
    at decoration: that must not take a command down when the same code runs fine uncached.
    """
    global _cache_warned
    if numba is None:
        import numba
    try:
        return numba.njit(*args, **options)(function)
    except Exception as error:
        if not options.get("cache"):
            raise
        compiled = numba.njit(*args, **{**options, "cache": False})(function)
        if not _cache_warned:
            _cache_warned = True
            import warnings

            warnings.warn(
                f"numba cannot cache compiled code ({str(error).splitlines()[0]}); compiling without a cache "
                "(set NUMBA_CACHE_DIR to a writable folder to keep it)",
                RuntimeWarning,
                stacklevel=3,
            )
        return compiled


def active() -> bool:
    """Whether compiled code is on in this process."""
    return _active


def activate() -> bool:
    """Switch compiled code on for the rest of the process; False if numba is not available.

    Every kernel is handed to numba (compiled, or loaded from numba's cache, at its first call), and
    every module holding kernels gets the compiled functions in its namespace, so compiled kernels call
    each other compiled.
    """
    global _active
    if _active:
        return True
    if not COMPILED or _held.depth:
        return False
    try:
        import numba
    except ImportError:  # installed but broken: stay plain
        return False
    try:
        compiled = [_compile(k.py_func, k.signatures, k.options, numba) for k in _kernels]
    except Exception:  # numba cannot compile here at all: stay plain
        return False
    for kernel, function in zip(_kernels, compiled, strict=True):
        kernel.compiled = function
    for name in {kernel.__module__ for kernel in _kernels}:
        namespace = vars(sys.modules[name]) if name in sys.modules else {}
        for key, value in list(namespace.items()):
            if isinstance(value, Kernel) and value.compiled is not None:
                namespace[key] = value.compiled
    _active = True
    return True


def plain_seconds() -> float:
    """Seconds spent in plain-Python kernel calls so far (toward :data:`PLAIN_SECONDS`)."""
    return _plain_seconds


__all__ = [
    "COMPILED",
    "COMPILE_SECONDS",
    "PLAIN_SECONDS",
    "Kernel",
    "activate",
    "active",
    "held",
    "is_held",
    "njit",
    "plain_seconds",
    "would_compile",
]
