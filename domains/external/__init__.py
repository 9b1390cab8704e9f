"""Domain ``json-lines``: any program that speaks JSON lines (see :mod:`egta_core.building.blackbox`).

``egta game json-lines --param command="python my_sim.py" --param roles="leader,follower;leader,follower"
-o game.json`` builds the role-sequence meta-game by sending the program one profile per
line. Parameters (all strings on the command line):

- ``command``: the program and its arguments (required);
- ``roles``: each player's role names, players separated by ``;``, roles by ``,``;
- ``players``: player names separated by ``,`` (default ``P1``, ``P2``, ...);
- ``state``: the start state, numbers separated by ``,`` (sent to the program as is);
- ``time_limit``: seconds one profile may take (default 60);
- ``version``: the program's version; change it whenever its numbers may change (it is
  part of every cache key, like all the other parameters).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from egta_core.building.blackbox import JsonLinesSimulator
from egta_core.building.roles import RoleSet
from egta_core.contracts import ParameterInfo
from egta_core.errors import EgtaError, UnknownNameError

PARAMETERS = ("command", "roles", "players", "state", "time_limit", "version")


class JsonLinesDomain:
    """A domain whose profiles an external JSON-lines program evaluates."""

    name = "json-lines"
    summary = "any program speaking JSON lines on stdin/stdout: one profile in, one line of costs out"
    simulator = None  # profile-level only: its evaluator runs whole profiles

    @classmethod
    def parameter_info(cls) -> list[ParameterInfo]:
        """Every ``--param`` of the domain (all strings on the command line)."""
        return [
            ParameterInfo("command", None, "", "the program and its arguments (required)"),
            ParameterInfo(
                "roles", "leader,follower;leader,follower", "", "role names: players split by ';', roles by ','"
            ),
            ParameterInfo("players", "P1,P2,...", "", "player names split by ','"),
            ParameterInfo("state", "0", "", "the start state: numbers split by ',' (sent to the program as is)"),
            ParameterInfo("time_limit", 60.0, "s", "seconds one profile may take before the program is restarted"),
            ParameterInfo("version", "1", "", "the program's version; change it whenever its numbers may change"),
        ]

    def __init__(self, **parameters: str) -> None:
        for key in parameters:
            if key not in PARAMETERS:
                raise UnknownNameError("parameter", key, PARAMETERS)
        if not parameters.get("command"):
            raise EgtaError("domain 'json-lines' needs --param command='PROGRAM ARGS'")
        self.command = str(parameters["command"])
        role_text = str(parameters.get("roles", "leader,follower;leader,follower"))
        self.roles = RoleSet([[r.strip() for r in player.split(",") if r.strip()] for player in role_text.split(";")])
        names = str(parameters.get("players", ""))
        self.players = (
            tuple(p.strip() for p in names.split(",")) if names else tuple(f"P{i + 1}" for i in range(len(self.roles)))
        )
        if len(self.players) != len(self.roles):
            raise EgtaError(f"{len(self.players)} player names for {len(self.roles)} role lists")
        try:
            self.state = np.array([float(v) for v in str(parameters.get("state", "0")).split(",")])
            self.time_limit = float(parameters.get("time_limit", 60))
        except ValueError as error:
            raise EgtaError(f"domain 'json-lines': {error}") from None
        self.version = str(parameters.get("version", "1"))
        self.evaluator = JsonLinesSimulator(self.command, self.roles, time_limit=self.time_limit)

    @property
    def parameters(self) -> Mapping[str, Any]:
        """Every parameter (part of each cache key)."""
        return {
            "command": self.command,
            "roles": [list(r) for r in self.roles],
            "players": list(self.players),
            "time_limit": self.time_limit,
            "version": self.version,
        }

    def initial_state(self) -> np.ndarray:
        """The start state given by ``--param state=...``."""
        return self.state.copy()
