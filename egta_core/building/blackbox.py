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

import ctypes
import json
import logging
import math
import os
import selectors
import shlex
import signal
import subprocess
import sys
import time
from collections.abc import Sequence

import numpy as np

from egta_core.errors import EgtaError, SimulatorUnavailableError


class ProfileError(Exception):
    """One profile could not be evaluated (the message says why)."""


class ProtocolError(ProfileError):
    """The program broke the protocol (out of step, bad line): it is restarted."""


#: Longest answer line read from a program (bytes); a longer one is a protocol error.
MAX_LINE_BYTES = 1 << 20
#: Lines that are not the awaited answer (banners, warnings) a program may write per request before it fails.
MAX_SKIPPED_LINES = 10_000
#: How many such lines are logged (all are counted in ``skipped_lines``).
SHOWN_LINES = 3
LOG = logging.getLogger(__name__)
_PR_SET_PDEATHSIG = 1


def _own_session() -> None:
    """In the child, before exec: die with the parent (Linux) — the group is killed by the parent otherwise."""
    if sys.platform.startswith("linux"):
        try:
            ctypes.CDLL(None).prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
        except (OSError, AttributeError):  # pragma: no cover
            pass


class JsonLinesSimulator:
    """A profile evaluator backed by an external JSON-lines program, treated as an untrusted peer.

    Parameters
    ----------
    command : str or sequence of str
        The program and its arguments (a string is split like a shell would).
    roles : sequence of sequence of str
        Each player's role names (sent as ``schedule``).
    time_limit : float, optional
        Seconds one profile may take (finite, > 0); past it the program is killed and restarted.

    Notes
    -----
    The program runs in its own session (process group); every kill — time limit, protocol
    error, :meth:`close` — kills the whole group, so a shell wrapper's children go too, and
    on Linux the program is killed if the process that started it dies. Reads are bounded
    in time (``time_limit``, a partial line included) and size (:data:`MAX_LINE_BYTES`). An
    answer must be one JSON object carrying the id asked for and ``costs`` that are JSON
    numbers (not booleans, not strings). On any protocol error — a stray line, a duplicated
    answer, a wrong id, bad JSON — the program is restarted and only the profile in flight
    fails (the builder retries it).
    """

    def __init__(
        self, command: str | Sequence[str], roles: Sequence[Sequence[str]], *, time_limit: float | None = 60.0
    ) -> None:
        if isinstance(command, str):
            try:
                command = shlex.split(command)
            except ValueError as error:
                raise EgtaError(f"the external simulator command does not parse: {error}") from None
        self.command = list(command)
        if not self.command:
            raise EgtaError("the external simulator command is empty")
        if time_limit is not None and (
            isinstance(time_limit, bool)
            or not isinstance(time_limit, int | float)
            or not math.isfinite(time_limit)
            or time_limit <= 0
        ):
            raise EgtaError(f"time_limit must be a finite number of seconds > 0, got {time_limit!r}")
        self.roles = [list(r) for r in roles]
        self.time_limit = time_limit
        self._process: subprocess.Popen | None = None
        self._buffer = b""
        #: Lines the program wrote that were not an answer (skipped, the first few logged).
        self.skipped_lines = 0
        self._next_id = 0

    # the running program stays with the process that started it
    def __getstate__(self) -> dict:
        state = dict(self.__dict__)
        state["_process"] = None
        state["_buffer"] = b""
        return state

    def _start(self) -> subprocess.Popen:
        if self._process is None or self._process.poll() is not None:
            if self._process is not None:
                self._kill()  # its group may still hold children
            try:
                self._process = subprocess.Popen(
                    self.command,
                    stdin=subprocess.PIPE,
                    stdout=subprocess.PIPE,
                    start_new_session=True,
                    preexec_fn=_own_session,
                )
            except OSError as error:
                raise SimulatorUnavailableError(
                    f"cannot start the external simulator {self.command[0]!r}: {error.strerror or error}"
                ) from None
            self._buffer = b""
        return self._process

    def _kill(self) -> None:
        process, self._process = self._process, None
        self._buffer = b""
        if process is None:
            return
        try:
            os.killpg(process.pid, signal.SIGKILL)  # the whole session: wrappers and their children
        except (ProcessLookupError, PermissionError, OSError):
            pass
        try:
            process.kill()
            process.wait(timeout=5)
        except (OSError, subprocess.TimeoutExpired):
            pass
        for stream in (process.stdin, process.stdout):
            try:
                if stream is not None:
                    stream.close()
            except OSError:
                pass

    def close(self) -> None:
        """Stop the program (end of its input, then its whole process group)."""
        process = self._process
        if process is not None and process.poll() is None:
            try:
                if process.stdin is not None:
                    process.stdin.close()
                process.wait(timeout=5)
            except (OSError, subprocess.TimeoutExpired):
                pass
        self._kill()

    def _readline(self, process: subprocess.Popen, deadline: float | None) -> bytes:
        """One line (without the newline), bounded by ``deadline`` and :data:`MAX_LINE_BYTES`; b"" at end of file."""
        stdout = process.stdout
        assert stdout is not None  # started with stdout=PIPE
        descriptor = stdout.fileno()
        with selectors.DefaultSelector() as selector:
            selector.register(descriptor, selectors.EVENT_READ)
            while b"\n" not in self._buffer:
                if len(self._buffer) > MAX_LINE_BYTES:
                    raise ProtocolError(f"an answer longer than {MAX_LINE_BYTES} bytes")
                remaining = None if deadline is None else deadline - time.monotonic()
                if remaining is not None and (remaining <= 0 or not selector.select(remaining)):
                    raise TimeoutError
                chunk = os.read(descriptor, 65536)
                if not chunk:
                    if self._buffer:
                        raise ProtocolError(f"the program exited mid-line: {self._buffer[:80]!r}")
                    return b""
                self._buffer += chunk
        line, _, self._buffer = self._buffer.partition(b"\n")
        if len(line) > MAX_LINE_BYTES:
            raise ProtocolError(f"an answer longer than {MAX_LINE_BYTES} bytes")
        return line

    def evaluate_one(self, state: np.ndarray, schedule: np.ndarray, steps_per_role: int) -> np.ndarray:
        """Costs ``(N,)`` of one profile; raises :class:`ProfileError` (the program restarted if needed)."""
        process = self._start()
        if self._buffer:  # a line nobody asked for, left from the last answer: out of step
            self._kill()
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
            stdin.write((json.dumps(request) + "\n").encode())
            stdin.flush()
            line = self._answer_line(process, deadline, self._next_id)
        except TimeoutError:
            self._kill()
            raise ProfileError(f"no answer within {self.time_limit:g} s (the program was restarted)") from None
        except ProtocolError as error:
            self._kill()
            raise ProfileError(f"{error} (the program was restarted)") from None
        except OSError:
            self._kill()
            raise ProfileError("the program exited") from None
        if not line:
            code = process.poll()
            self._kill()
            raise ProfileError(f"the program exited (status {code}) without answering")
        try:
            return self._costs(line, self._next_id)
        except ProtocolError as error:
            self._kill()  # out of step with the program: start afresh, only this profile fails
            raise ProfileError(f"{error} (the program was restarted)") from None

    def _answer_line(self, process: subprocess.Popen, deadline: float | None, expected_id: int) -> bytes:
        """The program's answer to request ``expected_id``: the first line that is a JSON object with that id.

        Real programs chatter on stdout (a library's banner, a warning): every other line is skipped —
        counted in :attr:`skipped_lines`, the first :data:`SHOWN_LINES` logged — up to
        :data:`MAX_SKIPPED_LINES` per request; the deadline bounds the whole wait.
        """
        for _ in range(MAX_SKIPPED_LINES + 1):
            line = self._readline(process, deadline)
            if not line or _answers(line, expected_id):
                return line
            self.skipped_lines += 1
            if self.skipped_lines <= SHOWN_LINES:
                LOG.warning("%s wrote a line that is not its answer (skipped): %r", self.command[0], line[:200])
        raise ProtocolError(f"{MAX_SKIPPED_LINES} lines in a row that are not the answer to request {expected_id}")

    def _costs(self, line: bytes, expected_id: int) -> np.ndarray:
        try:
            answer = json.loads(line)  # NaN / Infinity parse, then fail the finiteness check below
        except (json.JSONDecodeError, UnicodeDecodeError, RecursionError, ValueError) as error:
            raise ProtocolError(f"not a JSON line ({error}): {line.strip()[:80]!r}") from None
        if not isinstance(answer, dict):
            raise ProtocolError(f"expected a JSON object, got {line.strip()[:80]!r}")
        if answer.get("id") != expected_id:
            raise ProtocolError(f"answer for id {answer.get('id')!r}, expected {expected_id}")
        if "error" in answer:
            raise ProfileError(f"the program reported: {answer['error']}")
        costs = answer.get("costs")
        n = len(self.roles)
        if not isinstance(costs, list) or len(costs) != n:
            raise ProfileError(f"'costs' must be a list of {n} numbers, got {costs!r:.80}")
        if not all(isinstance(c, int | float) and not isinstance(c, bool) for c in costs):
            raise ProfileError(f"'costs' must be JSON numbers (not booleans or strings), got {costs!r:.80}")
        values = np.array([float(c) for c in costs])
        if not np.isfinite(values).all():
            raise ProfileError(f"non-finite costs {costs!r:.80}")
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
            if self._process is not None:
                self._kill()
        except Exception:
            pass


def _answers(line: bytes, expected_id: int) -> bool:
    """Whether ``line`` is meant as the answer to request ``expected_id``: a JSON object carrying that id.

    Anything else — text, another JSON value, an object for another request — is chatter to skip. The
    answer itself is then checked in full (its costs) by ``_costs``.
    """
    try:
        answer = json.loads(line)
    except (ValueError, RecursionError):  # not JSON (UnicodeDecodeError is a ValueError)
        return False
    return isinstance(answer, dict) and answer.get("id") == expected_id
