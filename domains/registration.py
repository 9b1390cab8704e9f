"""The entry points of egtakit's built-in domains: light registration objects.

Each names its domain class as a lazy ``"module:attr"`` factory, so listing domains
imports no simulator (nor numba or matplotlib); the class is imported when the domain
is first built.
"""

from __future__ import annotations

from egta_core.plugins.registry import LazyDomains, LazyEntry

_PACKAGE = __name__.rpartition(".")[0]

collaborative_transport = LazyDomains(
    [
        LazyEntry(
            "collaborative-transport",
            f"{_PACKAGE}.collaborative_transport.domain:CollaborativeTransport",
            (
                "two robots (or a team, robots=N) carry a rod past humans; roles leader and follower "
                "(the paper's case study)"
            ),
            {
                "experiment": True,
                "optional": {
                    "numba": "the numpy simulator runs instead of the compiled one (same numbers to 1e-12, slower "
                    "planning); pip install 'egtakit[fast]'",
                    "matplotlib": "no figures (CSV and JSON are still written); pip install 'egtakit[plots]'",
                },
            },
        )
    ]
)
json_lines = LazyDomains(
    [
        LazyEntry(
            "json-lines",
            f"{_PACKAGE}.external:JsonLinesDomain",
            "any program speaking JSON lines on stdin/stdout: one profile in, one line of costs out",
        )
    ]
)
