"""Compiled loops where they pay: numba's ``njit``, loaded only when compiling is worth its one-off cost.

egtakit's compiled code (the transport kernel, Lemke–Howson's pivoting, vertex enumeration's walk, the
pure-profile scorer) is written so the same function also runs as plain Python. :func:`njit` marks such
a function a :class:`Kernel`: it runs as plain Python until compiled code is switched on in the process,
then as numba's compiled function. Both give the same numbers (tests compare them bit for bit).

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

import importlib.util
import os
import sys
import threading
import time
from collections.abc import Callable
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
            import numba

            return numba.njit(*args, **options)(function)
        kernel = Kernel(function, options, args)
        _kernels.append(kernel)
        return kernel

    return wrap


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
    if not COMPILED:
        return False
    try:
        import numba
    except ImportError:  # installed but broken: stay plain
        return False
    for kernel in _kernels:
        kernel.compiled = numba.njit(*kernel.signatures, **kernel.options)(kernel.py_func)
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


__all__ = ["COMPILED", "PLAIN_SECONDS", "Kernel", "activate", "active", "njit", "plain_seconds"]
