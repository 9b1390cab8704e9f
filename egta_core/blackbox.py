"""Simulators outside Python: a program that speaks JSON lines on stdin/stdout.

The program reads one request per line and answers each with one line::

    -> {"id": 7, "state": [0.0, 1.5], "schedule": [["leader", "follower"], ["follower", "leader"]],
        "roles": [[0, 1], [1, 0]], "steps_per_role": 33}
    <- {"id": 7, "costs": [12.5, 9.25]}

``schedule`` gives every player's role name in each segment (``roles``, the same as
indices); ``costs`` holds one number per player, lower is better. A line
``{"id": 7, "error": "why"}`` reports a failure. The program stays running between
profiles; stderr is passed through. Any language will do (see
``docs/external_simulators.md``).

:class:`JsonLinesSimulator` runs the program (one copy per worker process, started on
first use), enforces a per-profile time limit (the program is killed and restarted),
and turns crashes, bad lines, errors and non-finite costs into per-profile failures that
the builder retries and reports.
"""

from __future__ import annotations

import json
import math
import os
import selectors
import shlex
import subprocess
import time
from collections.abc import Sequence

import numpy as np

from egta_core.errors import EgtaError


class ProfileError(Exception):
    """One profile could not be evaluated (the message says why)."""


class JsonLinesSimulator:
    """A profile evaluator backed by an external JSON-lines program.

    Parameters
    ----------
    command : str or sequence of str
        The program and its arguments (a string is split like a shell would).
    roles : sequence of sequence of str
        Each player's role names (sent as ``schedule``).
    time_limit : float, optional
        Seconds one profile may take; the program is killed and restarted past it.
    """

    def __init__(
        self, command: str | Sequence[str], roles: Sequence[Sequence[str]], *, time_limit: float | None = 60.0
    ) -> None:
        self.command = shlex.split(command) if isinstance(command, str) else list(command)
        if not self.command:
            raise EgtaError("the external simulator command is empty")
        self.roles = [list(r) for r in roles]
        self.time_limit = time_limit
        self._process: subprocess.Popen | None = None
        self._next_id = 0

    # the running program stays with the process that started it
    def __getstate__(self) -> dict:
        state = dict(self.__dict__)
        state["_process"] = None
        return state

    def _start(self) -> subprocess.Popen:
        if self._process is None or self._process.poll() is not None:
            try:
                self._process = subprocess.Popen(
                    self.command, stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, bufsize=1
                )
            except OSError as error:
                raise EgtaError(f"cannot start the external simulator {self.command[0]!r}: {error.strerror}") from None
        return self._process

    def _kill(self) -> None:
        if self._process is not None:
            try:
                self._process.kill()
                self._process.wait(timeout=5)
            except (OSError, subprocess.TimeoutExpired):
                pass
            self._process = None

    def close(self) -> None:
        """Stop the program."""
        if self._process is not None and self._process.poll() is None:
            try:
                if self._process.stdin is not None:
                    self._process.stdin.close()
                self._process.wait(timeout=5)
            except (OSError, subprocess.TimeoutExpired):
                self._kill()
        self._process = None

    def _readline(self, process: subprocess.Popen, deadline: float | None) -> str:
        stdout = process.stdout
        assert stdout is not None  # started with stdout=PIPE
        if deadline is None:
            return stdout.readline()
        with selectors.DefaultSelector() as selector:
            selector.register(stdout, selectors.EVENT_READ)
            remaining = deadline - time.monotonic()
            if remaining <= 0 or not selector.select(remaining):
                raise TimeoutError
        return stdout.readline()

    def evaluate_one(self, state: np.ndarray, schedule: np.ndarray, steps_per_role: int) -> np.ndarray:
        """Costs ``(N,)`` of one profile; raises :class:`ProfileError`."""
        process = self._start()
        self._next_id += 1
        request = {
            "id": self._next_id,
            "state": [float(v) for v in state],
            "schedule": [[self.roles[i][int(r)] for i, r in enumerate(segment)] for segment in schedule],
            "roles": [[int(r) for r in segment] for segment in schedule],
            "steps_per_role": int(steps_per_role),
        }
        deadline = None if self.time_limit is None else time.monotonic() + self.time_limit
        stdin = process.stdin
        assert stdin is not None  # started with stdin=PIPE
        try:
            stdin.write(json.dumps(request) + "\n")
            stdin.flush()
            line = self._readline(process, deadline)
        except TimeoutError:
            self._kill()
            raise ProfileError(f"no answer within {self.time_limit:g} s (the program was restarted)") from None
        except (BrokenPipeError, OSError):
            self._kill()
            raise ProfileError("the program exited") from None
        if not line:
            code = process.poll()
            self._kill()
            raise ProfileError(f"the program exited (status {code}) without answering")
        try:
            answer = json.loads(line)
        except json.JSONDecodeError:
            raise ProfileError(f"not a JSON line: {line.strip()[:80]!r}") from None
        if not isinstance(answer, dict):
            raise ProfileError(f"expected a JSON object, got {line.strip()[:80]!r}")
        if "error" in answer:
            raise ProfileError(f"the program reported: {answer['error']}")
        if answer.get("id") != request["id"]:
            raise ProfileError(f"answer for id {answer.get('id')!r}, expected {request['id']}")
        costs = answer.get("costs")
        n = len(self.roles)
        if not isinstance(costs, list) or len(costs) != n:
            raise ProfileError(f"'costs' must be a list of {n} numbers, got {costs!r}")
        try:
            values = np.array([float(c) for c in costs])
        except (TypeError, ValueError):
            raise ProfileError(f"'costs' must be numbers, got {costs!r}") from None
        if not all(math.isfinite(v) for v in values):
            raise ProfileError(f"non-finite costs {costs!r}")
        return values

    def evaluate(self, state: np.ndarray, schedules: np.ndarray, steps_per_role: int) -> tuple[np.ndarray, list]:
        """Costs ``(P, N)`` (NaN where failed) and one error message or None per profile."""
        costs = np.full((len(schedules), len(self.roles)), np.nan)
        errors: list[str | None] = []
        for p, schedule in enumerate(schedules):
            try:
                costs[p] = self.evaluate_one(state, schedule, steps_per_role)
                errors.append(None)
            except ProfileError as failure:
                errors.append(str(failure))
        return costs, errors

    def __del__(self) -> None:  # best effort: do not leave programs behind
        try:
            if self._process is not None and os.getpid():
                self._kill()
        except Exception:
            pass
