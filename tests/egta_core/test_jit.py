"""egta_core.jit: kernels run as plain Python until compiled code pays, then compiled, with the same numbers.

The test session switches compiled code on at its start (``tests/conftest.py``), so each case that needs a
process where it is still off runs in a fresh interpreter.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from egta_core import jit
from egta_core.games.metagame import MetaGame
from egta_core.plugins.host import load_plugins
from egta_core.solving import run_solver

NUMBA = pytest.mark.skipif(not jit.COMPILED, reason="numba is not installed")


def fresh(code: str, **environment: str) -> dict:
    """Run ``code`` in a new interpreter; it prints one JSON object, returned here."""
    completed = subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code)],
        capture_output=True,
        text=True,
        env={**os.environ, **environment},
        timeout=300,
    )
    assert completed.returncode == 0, completed.stderr
    return json.loads(completed.stdout.strip().splitlines()[-1])


def game_costs(seed: int, n: int) -> list:
    return np.random.default_rng(seed).normal(size=(n, n, 2)).tolist()


SOLVE = """
    import json, sys
    import numpy as np
    from egta_core import jit
    from egta_core.games.metagame import MetaGame
    from egta_core.plugins.host import load_plugins
    from egta_core.solving import run_solver

    host = load_plugins()
    game = MetaGame(np.array({costs}))
    answers = {{}}
    for name in ("lemke-howson", "vertex-enumeration", "pure-equilibria"):
        result = run_solver(host.solver(name), game)
        answers[name] = [np.concatenate(e.strategies).tolist() for e in result.equilibria]
    print(json.dumps({{"answers": answers, "numba": "numba" in sys.modules, "active": jit.active()}}))
"""


def in_process_answers(costs: list) -> dict:
    host, game = load_plugins(), MetaGame(np.array(costs))
    return {
        name: [np.concatenate(e.strategies).tolist() for e in run_solver(host.solver(name), game).equilibria]
        for name in ("lemke-howson", "vertex-enumeration", "pure-equilibria")
    }


@NUMBA
def test_a_small_game_is_solved_in_plain_python_without_importing_numba_and_with_the_compiled_numbers():
    assert jit.active()  # this session compiles (conftest)
    costs = game_costs(4, 6)
    plain = fresh(SOLVE.format(costs=costs))
    assert not plain["numba"] and not plain["active"]
    assert plain["answers"] == in_process_answers(costs)  # bit for bit on this game (to rounding in general)
    assert len(plain["answers"]["vertex-enumeration"]) >= 1


@NUMBA
def test_plain_and_compiled_answers_agree_to_rounding_not_always_bit_for_bit():
    # the docs promised "the same numbers bit for bit"; compiled loops may round differently
    # (vertex enumeration 3.1e-15 apart on one 12x12 game), so the promise is: the same answers, to 1e-12
    games = [game_costs(seed, 8) for seed in range(2)] + [game_costs(seed, 5) for seed in range(3)]
    code = (
        "import json\nimport numpy as np\nfrom egta_core.games.metagame import MetaGame\n"
        "from egta_core.plugins.host import load_plugins\nfrom egta_core.solving import run_solver\n"
        "host = load_plugins()\nout = []\n"
        f"for costs in {games!r}:\n"
        "    game = MetaGame(np.array(costs))\n"
        "    out.append({n: sorted(np.concatenate(e.strategies).tolist()"
        " for e in run_solver(host.solver(n), game).equilibria)"
        " for n in ('lemke-howson', 'vertex-enumeration', 'pure-equilibria')})\n"
        "print(json.dumps({'answers': out}))\n"
    )
    plain = fresh(code, EGTA_NO_NUMBA="1")["answers"]
    for costs, answers in zip(games, plain, strict=True):
        compiled = in_process_answers(costs)
        for name, found in answers.items():
            assert len(found) == len(compiled[name]), name
            for a, b in zip(found, sorted(compiled[name]), strict=True):
                np.testing.assert_allclose(a, b, rtol=0, atol=1e-12, err_msg=name)


@NUMBA
def test_a_game_above_the_threshold_switches_vertex_enumeration_to_compiled_code():
    from egtakit_solvers.vertex_enumeration import COMPILE_ABOVE

    n = int(np.floor(np.sqrt(COMPILE_ABOVE))) + 1
    costs = game_costs(5, n)
    compiled = fresh(SOLVE.format(costs=costs))
    assert compiled["numba"] and compiled["active"]
    assert compiled["answers"] == in_process_answers(costs)
    # before the timed call: run_solver's prepare_for (loading numba counts in no solver's seconds)
    order = fresh(
        f"""
        import json
        import numpy as np
        from egta_core import jit
        from egta_core.games.metagame import MetaGame
        from egtakit_solvers.vertex_enumeration import VertexEnumeration
        small, big = MetaGame(np.zeros((2, 2, 2))), MetaGame(np.array({costs}))
        solver = VertexEnumeration()
        solver.prepare_for(small)
        after_small = jit.active()
        solver.prepare_for(big)
        print(json.dumps({{"small": after_small, "big": jit.active()}}))
        """
    )
    assert order == {"small": False, "big": True}


@NUMBA
def test_plain_time_past_the_budget_switches_compiled_code_on_and_kernels_call_each_other_compiled():
    out = fresh(
        """
        import json
        import numpy as np
        from egta_core import jit
        jit.PLAIN_SECONDS = 1e-9  # the first plain call spends it
        from egtakit_solvers import lemke_howson as lh
        costs = np.ascontiguousarray(np.random.default_rng(3).uniform(0, 10, size=(6, 7, 2)))
        before = type(lh._walk).__name__, jit.active()
        first = lh._solve_from(costs, 2, 10_000, lh.PIVOT_TOLERANCE)  # plain: the budget is spent by it
        second = lh._solve_from(costs, 2, 10_000, lh.PIVOT_TOLERANCE)  # compiled from here on
        after = type(lh._walk).__name__, jit.active()
        same = all(np.array_equal(a, b) for a, b in zip(first[:2], second[:2]))
        print(json.dumps({"before": before, "after": after, "same": same, "spent": jit.plain_seconds() > 0}))
        """
    )
    assert out["before"] == ["Kernel", False]
    assert out["after"][1] is True and out["after"][0] != "Kernel"  # the module holds numba's function now
    assert out["same"] and out["spent"]


@NUMBA
def test_numba_imported_by_someone_else_switches_compiled_code_on_at_the_next_kernel_call():
    out = fresh(
        """
        import json
        import numba
        import numpy as np
        from egta_core import jit
        from egta_core.games.metagame import MetaGame
        from egtakit_solvers import lemke_howson as lh
        lh.lemke_howson(MetaGame(np.ones((2, 2, 2))))
        print(json.dumps({"active": jit.active(), "spent": jit.plain_seconds()}))
        """
    )
    assert out == {"active": True, "spent": 0.0}


def test_egta_no_numba_keeps_everything_plain():
    out = fresh(
        """
        import json, sys
        from egta_core import jit
        print(json.dumps({"compiled": jit.COMPILED, "activated": jit.activate(), "numba": "numba" in sys.modules}))
        """,
        EGTA_NO_NUMBA="1",
    )
    assert out == {"compiled": False, "activated": False, "numba": False}


@NUMBA
def test_the_transport_simulator_asks_for_compiled_code():
    out = fresh(
        """
        import json
        from egta_core import jit
        from egtakit_domains.collaborative_transport.simulator import TransportSimulator
        simulator = TransportSimulator()
        print(json.dumps({"compiled": simulator.compiled, "active": jit.active()}))
        """
    )
    assert out == {"compiled": True, "active": True}


def test_njit_marks_kernels_in_both_forms_until_compiled_code_is_on_then_hands_numba_the_function():
    out = fresh(
        """
        import json
        from egta_core import jit

        def double(x):
            return 2 * x

        bare, configured = jit.njit(double), jit.njit(cache=False)(double)
        typed = jit.njit("int64(int64)")(double)  # a signature: compiled eagerly once compiled code is on
        plain = [type(bare).__name__, type(configured).__name__, bare(3), configured(4), bare.py_func is double]
        plain.append(typed(7))
        held = {"kernel": bare}  # not a module global: activate() leaves it a Kernel, which forwards
        switched = jit.activate()
        later = jit.njit(double)
        print(json.dumps({"plain": plain, "switched": switched, "later": type(later).__name__, "value": later(5),
                          "global": type(bare).__name__, "forwarded": held["kernel"](6),
                          "typed": [str(t) for t in getattr(typed, "signatures", [])],
                          "repr": repr(held["kernel"])}))
        """
    )
    assert out["plain"] == ["Kernel", "Kernel", 6, 8, True, 14]
    if jit.COMPILED:
        assert out["switched"] and out["later"] == out["global"] == "CPUDispatcher" and "(compiled)" in out["repr"]
        assert out["typed"] == ["(int64,)"]
    assert out["value"] == 10 and out["forwarded"] == 12


def test_egta_solve_of_an_8x8_game_does_not_load_numba(tmp_path):
    from egta_core.formats import save_game

    path = tmp_path / "game.csv"
    save_game(MetaGame(np.array(game_costs(6, 8))), path)
    out = fresh(
        f"""
        import contextlib, io, json, sys
        from egta_core.cli.app import main
        with contextlib.redirect_stdout(io.StringIO()) as printed:
            code = main(["solve", {str(path)!r}])
        table = "lemke-howson" in printed.getvalue()
        print(json.dumps({{"code": code, "numba": "numba" in sys.modules, "table": table}}))
        """
    )
    assert out == {"code": 0, "numba": False, "table": True}


@NUMBA
def test_numba_unable_to_write_its_cache_compiles_uncached_instead_of_crashing(monkeypatch):
    # a read-only install with no writable home: numba.njit(cache=True) raises "no locator available"
    # at decoration, which crashed core commands; every compile (activate, and kernels defined after it)
    # goes through jit._compile, simulated here by numba's own error at the same place
    import numba

    real = numba.njit

    def njit(*args, **options):
        if options.get("cache"):
            raise RuntimeError("cannot cache function 'walk': no locator available for file '/ro/x.py'")
        return real(*args, **options)

    def double(x):
        return 2 * x

    monkeypatch.setattr(numba, "njit", njit)
    monkeypatch.setattr(jit, "_cache_warned", False)
    with pytest.warns(RuntimeWarning, match="numba cannot cache compiled code .*no locator available"):
        compiled = jit._compile(double, (), {"cache": True})
    assert compiled(21) == 42 and compiled.py_func is double
    monkeypatch.setattr(numba, "njit", lambda *a, **o: (_ for _ in ()).throw(RuntimeError("no compiler")))
    with pytest.raises(RuntimeError, match="no compiler"):  # activate() catches this and stays plain
        jit._compile(double, (), {})


_SHORT_LIMIT = """
    import json, sys
    import numpy as np
    from egta_core import jit
    from egta_core.games.metagame import MetaGame
    from egta_core.plugins.host import load_plugins
    from egta_core.solving import run_solver

    game = MetaGame(np.random.default_rng(1).normal(size=(12, 12, 2)))
    result = run_solver(load_plugins().solver("vertex-enumeration"), game, time_limit={limit})
    print(json.dumps({{"notes": result.notes, "active": jit.active(), "numba": "numba" in sys.modules,
                      "status": result.status}}))
"""


@NUMBA
def test_a_time_limit_too_short_to_compile_in_runs_plain_and_says_so():
    # --time-limit 0.05 on a fresh process spent ~3 s compiling first (excluded from the limit)
    answer = fresh(_SHORT_LIMIT.format(limit=0.05))
    assert not answer["active"] and not answer["numba"], answer
    assert any("ran as plain Python: compiling" in n and "would not fit the time limit" in n for n in answer["notes"])
    long = fresh(_SHORT_LIMIT.format(limit=60.0))  # a limit compiling fits in: compiled, no note
    assert long["active"] and not any("plain Python" in n for n in long["notes"]), long


def test_without_numba_a_large_walk_names_the_extra_that_would_speed_it_up():
    answer = fresh(_SHORT_LIMIT.format(limit=0.05), EGTA_NO_NUMBA="1")
    assert any("pip install 'egtakit[fast]'" in n for n in answer["notes"]), answer
    small = fresh(_SHORT_LIMIT.replace("(12, 12, 2)", "(5, 5, 2)").format(limit=5.0), EGTA_NO_NUMBA="1")
    assert not any("plain Python" in n for n in small["notes"]), small  # small games lose nothing plain
