"""The conformance kit: checks that plugin authors run in their own test suites.

Every check is a plain function that raises :class:`ConformanceError` (an
``AssertionError`` and an :class:`~egta_core.errors.EgtaError`) naming the broken rule.

- :func:`check_simulator` runs every simulator check: shapes and dtypes, finite output,
  determinism, zero steps change nothing, a batch equals the loop of its singles (a seeded
  sample of :data:`SINGLES_SAMPLE` rows; all with ``singles=None``), ``advance(s, r, a + b)``
  equals two calls, bad input raises an egtakit error, and a noisy simulator's ``sample(seed)``
  fixes its realization — twice here, in another process, and differently for another seed;
- :func:`check_solver` runs every solver check on small reference games: the solver's
  attributes, valid mixed profiles (one probability vector per player), the same answer
  for the same seed, ``supports()`` honoured, our own error type for an incomplete game,
  a deadline in the past respected, the prisoner's dilemma solved;
- :func:`check_domain` runs every domain check: the required members of
  :class:`~egta_core.contracts.Domain`, a cache key, and each optional member the domain
  has (``version``, ``is_done``, ``planning_defaults``, ``parameter_info``,
  ``write_episode`` on a short episode, ``evaluator``), after the simulator checks;
- :func:`parametrize_with_checks` turns a list of solvers, domains or
  :class:`SimulatorCase` objects into a ``pytest.mark.parametrize`` with one test id per
  (plugin, check), as scikit-learn's ``parametrize_with_checks`` does::

      from egta_core.testing import parametrize_with_checks

      @parametrize_with_checks([MySolver(), MyDomain()])
      def test_conformance(plugin, check):
          check(plugin)
"""

from __future__ import annotations

import functools
import itertools
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from egta_core.building.roles import Simulator
from egta_core.errors import EgtaError
from egta_core.games.metagame import MetaGame
from egta_core.solving.contract import SolverOutput
from egta_core.solving.running import run_solver


class ConformanceError(EgtaError, AssertionError):
    """A plugin breaks the contract; the message says which rule."""


#: Kept for code written against the first version of the kit.
SimulatorCheckError = ConformanceError


def _fail(rule: str, detail: str) -> None:
    raise ConformanceError(f"check {rule!r} failed: {detail}")


# ------------------------------------------------------------------ simulators
@dataclass
class SimulatorCase:
    """A simulator with a valid start state and each player's number of roles."""

    simulator: Simulator
    state: np.ndarray
    role_counts: Sequence[int]
    name: str = ""

    @classmethod
    def from_domain(cls, domain) -> SimulatorCase:
        """The case of a registered domain (its simulator, initial state and roles)."""
        return cls(
            domain.simulator,
            domain.initial_state(),
            [len(r) for r in domain.roles],
            getattr(domain, "name", type(domain).__name__),
        )


def _joint(case: SimulatorCase) -> tuple[np.ndarray, np.ndarray]:
    joints = np.array(list(itertools.product(*(range(c) for c in case.role_counts))), dtype=np.int64)
    return np.repeat(np.asarray(case.state, dtype=float)[None, :], len(joints), axis=0), joints


def check_simulator_attributes(case: SimulatorCase) -> None:
    """``num_players``, ``state_size`` and a non-empty ``version`` string."""
    sim = case.simulator
    if not isinstance(getattr(sim, "version", None), str) or not sim.version:
        _fail("version", "simulator.version must be a non-empty string (it is part of every cache key)")
    if sim.num_players != len(case.role_counts):
        _fail("num_players", f"num_players is {sim.num_players}, the case has {len(case.role_counts)} role lists")
    if np.shape(case.state) != (sim.state_size,):
        _fail("state shape", f"state has shape {np.shape(case.state)}, state_size is {sim.state_size}")


def check_simulator_shapes(case: SimulatorCase, steps: int = 3) -> None:
    """``advance`` returns float states ``(B, n)`` and costs ``(B, N)``, all finite."""
    batch, joints = _joint(case)
    states, costs = case.simulator.advance(batch.copy(), joints.copy(), steps)
    states, costs = np.asarray(states), np.asarray(costs)
    if states.shape != batch.shape:
        _fail("shapes", f"advance returned states of shape {states.shape}, expected {batch.shape}")
    if costs.shape != (len(joints), case.simulator.num_players):
        _fail(
            "shapes",
            f"advance returned costs of shape {costs.shape}, expected {(len(joints), case.simulator.num_players)}",
        )
    if states.dtype.kind != "f" or costs.dtype.kind != "f":
        _fail("dtypes", f"states and costs must be float arrays, got {states.dtype} and {costs.dtype}")
    if not (np.isfinite(states).all() and np.isfinite(costs).all()):
        _fail("finite", "advance returned NaN or inf")


def check_simulator_deterministic(case: SimulatorCase, steps: int = 3) -> None:
    """Two identical calls give identical results."""
    batch, joints = _joint(case)
    first = case.simulator.advance(batch.copy(), joints.copy(), steps)
    second = case.simulator.advance(batch.copy(), joints.copy(), steps)
    if not (np.array_equal(first[0], second[0]) and np.array_equal(first[1], second[1])):
        _fail("determinism", "two identical calls gave different results")


#: Joint roles :func:`check_simulator_batch_equals_singles` simulates alone by default (a seeded sample of them;
#: every one with ``singles=None``): with many agents the joint roles are thousands, each one a call.
SINGLES_SAMPLE = 64


def check_simulator_batch_equals_singles(
    case: SimulatorCase, steps: int = 3, singles: int | None = SINGLES_SAMPLE
) -> None:
    """Each row of a batch equals the same state simulated alone.

    The whole batch is every joint role; ``singles`` of its rows (a seeded sample, the first and last always
    among them) are then simulated one at a time and compared — all of them with ``singles=None``.
    """
    batch, joints = _joint(case)
    states, costs = case.simulator.advance(batch.copy(), joints.copy(), steps)
    rows = np.arange(len(joints))
    if singles is not None and len(rows) > singles:
        inner = np.random.default_rng(0).choice(rows[1:-1], size=max(0, singles - 2), replace=False)
        rows = np.unique(np.concatenate([[0, len(joints) - 1], inner]))
    for row in rows:
        joint = joints[row]
        alone_states, alone_costs = case.simulator.advance(batch[row : row + 1].copy(), joint[None, :].copy(), steps)
        if not (
            np.allclose(alone_states[0], states[row], rtol=1e-12, atol=1e-12)
            and np.allclose(alone_costs[0], costs[row], rtol=1e-12, atol=1e-12)
        ):
            _fail("batch = loop of singles", f"joint roles {joint.tolist()} differ when simulated alone")


def check_simulator_zero_steps(case: SimulatorCase) -> None:
    """Advancing 0 steps returns the states unchanged and zero costs."""
    batch, joints = _joint(case)
    states, costs = case.simulator.advance(batch.copy(), joints.copy(), 0)
    if not (np.array_equal(states, batch) and not np.any(costs)):
        _fail("zero steps", "advancing 0 steps must return the states unchanged and zero costs")


def check_simulator_composition(case: SimulatorCase, steps: int = 3) -> None:
    """``advance(s, r, 1)`` then ``advance(., r, steps - 1)`` equals ``advance(s, r, steps)``."""
    batch, joints = _joint(case)
    whole = case.simulator.advance(batch.copy(), joints.copy(), steps)
    first = case.simulator.advance(batch.copy(), joints.copy(), 1)
    rest = case.simulator.advance(np.asarray(first[0]).copy(), joints.copy(), steps - 1)
    if not (
        np.allclose(rest[0], whole[0], rtol=1e-12, atol=1e-12)
        and np.allclose(np.asarray(first[1]) + rest[1], whole[1], rtol=1e-12, atol=1e-12)
    ):
        _fail("composition", f"advance(s, r, 1) then advance(., r, {steps - 1}) differs from advance(s, r, {steps})")


def check_simulator_bad_input(case: SimulatorCase) -> None:
    """Roles of the wrong shape raise an egtakit error, not an error from deep inside numpy."""
    batch, joints = _joint(case)
    try:
        case.simulator.advance(batch.copy(), joints[:, :1].copy() if joints.shape[1] > 1 else joints[:0], 1)
    except EgtaError:
        return
    except Exception as error:
        _fail("bad input", f"roles of the wrong shape raised {type(error).__name__}, not an egtakit error")
    _fail("bad input", "roles of the wrong shape were accepted")


def _sampled_run(simulator, seed: int, batch: np.ndarray, joints: np.ndarray, steps: int) -> tuple[np.ndarray, ...]:
    states, costs = simulator.sample(seed).advance(batch.copy(), joints.copy(), steps)
    return np.asarray(states, dtype=float), np.asarray(costs, dtype=float)


_SUBPROCESS_RUN = """
import pickle, sys
from egta_core.testing import _sampled_run
simulator, seed, batch, joints, steps = pickle.load(sys.stdin.buffer)
sys.stdout.buffer.write(pickle.dumps(_sampled_run(simulator, seed, batch, joints, steps)))
"""


def check_simulator_samples(case: SimulatorCase, steps: int = 3) -> None:
    """A noisy simulator's ``sample(seed)`` (:class:`~egta_core.contracts.Stochastic`): a simulator of the same
    contract; the same seed gives the same numbers — twice here and in another process (a fresh interpreter
    with another hash seed, so a realization seeded from ``hash(str)`` or global state shows) — and different
    seeds different numbers. A simulator without ``sample`` passes.
    """
    import pickle
    import subprocess
    import sys

    from egta_core.contracts import Simulator, Stochastic, implements

    sim = case.simulator
    if not implements(sim, Stochastic):
        return
    players, size = case.simulator.num_players, case.simulator.state_size
    realization = sim.sample(11)
    if not implements(realization, Simulator):
        _fail("sample(seed)", f"sample(11) returned {type(realization).__name__}, not a simulator (advance, ...)")
    if (realization.num_players, realization.state_size) != (players, size):
        _fail("sample(seed)", "sample(11) has another num_players or state_size than the simulator")
    batch, joints = _joint(case)
    first = _sampled_run(sim, 11, batch, joints, steps)
    if not all(np.array_equal(a, b) for a, b in zip(first, _sampled_run(sim, 11, batch, joints, steps), strict=True)):
        _fail("sample(seed)", "sample(11) twice gave different numbers: the seed must fix the realization")
    if sim.is_stochastic and all(
        np.array_equal(a, b) for a, b in zip(first, _sampled_run(sim, 12, batch, joints, steps), strict=True)
    ):
        _fail("sample(seed)", "sample(11) and sample(12) gave the same numbers although is_stochastic is True")
    try:
        payload = pickle.dumps((sim, 11, batch, joints, steps))
    except Exception as error:
        _fail("sample(seed)", f"a noisy simulator must pickle (worker processes get it that way): {error}")
    environment = {**__import__("os").environ, "PYTHONHASHSEED": "12345"}
    done = subprocess.run(
        [sys.executable, "-c", _SUBPROCESS_RUN], input=payload, capture_output=True, env=environment, timeout=600
    )
    if done.returncode != 0:
        _fail("sample(seed)", f"sample(11) in another process failed: {done.stderr.decode(errors='replace')[-300:]}")
    there = pickle.loads(done.stdout)
    if not all(np.array_equal(a, b) for a, b in zip(first, there, strict=True)):
        _fail(
            "sample(seed)",
            "sample(11) gave other numbers in another process: seed it from the seed alone "
            "(numpy.random.default_rng(seed)), not from hash() or global state",
        )


SIMULATOR_CHECKS: tuple[Callable[[SimulatorCase], None], ...] = (
    check_simulator_attributes,
    check_simulator_shapes,
    check_simulator_deterministic,
    check_simulator_batch_equals_singles,
    check_simulator_zero_steps,
    check_simulator_composition,
    check_simulator_bad_input,
    check_simulator_samples,
)


def check_simulator(simulator, state: np.ndarray | None = None, role_counts: Sequence[int] | None = None) -> None:
    """Run every simulator check; ``simulator`` may also be a domain or a :class:`SimulatorCase`."""
    case = _simulator_case(simulator, state, role_counts)
    for check in SIMULATOR_CHECKS:
        check(case)


def _simulator_case(item, state=None, role_counts=None) -> SimulatorCase:
    if isinstance(item, SimulatorCase):
        return item
    if hasattr(item, "simulator") and hasattr(item, "initial_state") and item.simulator is not None:
        return SimulatorCase.from_domain(item)
    if state is None:
        raise EgtaError("check_simulator needs a start state for a bare simulator")
    return SimulatorCase(item, np.asarray(state, dtype=float), list(role_counts or [2] * item.num_players))


# --------------------------------------------------------------------- domains
def check_domain_members(domain) -> None:
    """The required members of :class:`~egta_core.contracts.Domain`, with consistent sizes."""
    from egta_core.contracts import Domain, HasEvaluator, ProfileEvaluator, implements

    missing = [
        m for m in ("name", "roles", "players", "parameters", "initial_state", "simulator") if not hasattr(domain, m)
    ]
    if missing or not implements(domain, Domain):
        _fail("domain members", f"missing {missing} (see egta_core.contracts.Domain)")
    if not isinstance(domain.name, str) or not domain.name:
        _fail("domain members", f"name must be a non-empty string, got {domain.name!r}")
    if len(domain.players) != len(domain.roles) or not all(len(r) >= 1 for r in domain.roles):
        _fail("domain members", f"{len(domain.players)} players for {len(domain.roles)} role lists")
    if not isinstance(domain.parameters, Mapping):
        _fail("domain members", f"parameters must be a mapping, got {type(domain.parameters).__name__}")
    state = np.asarray(domain.initial_state())
    if state.ndim != 1 or not np.issubdtype(state.dtype, np.floating) or not np.isfinite(state).all():
        _fail("domain members", f"initial_state() must be a finite 1-D float array, got {state.dtype} {state.shape}")
    has_evaluator = implements(domain, HasEvaluator) and domain.evaluator is not None
    if domain.simulator is None and not has_evaluator:
        _fail("domain members", "neither a simulator nor an evaluator")
    if has_evaluator and not implements(domain.evaluator, ProfileEvaluator):
        _fail("domain members", "evaluator has no evaluate(state, schedules, steps_per_role) method")


def check_domain_cache_key(domain) -> None:
    """A cache key can be made (a version is declared) and it changes with the start state."""
    from egta_core.building.builder import build_context

    state = np.asarray(domain.initial_state(), dtype=float)
    try:
        key = build_context(domain, state, 1)
    except EgtaError as error:
        _fail("cache key", str(error))
    if build_context(domain, state + 1.0, 1) == key or build_context(domain, state, 2) == key:
        _fail("cache key", "the key does not change with the start state or the steps per role")


def check_domain_optional_members(domain) -> None:
    """Each optional member the domain has follows its contract (``egta_core.contracts``)."""
    from egta_core.contracts import (
        DescribesParameters,
        EpisodeEnd,
        HasPlanningDefaults,
        ParameterInfo,
        PlanningDefaults,
        Versioned,
        implements,
    )

    if implements(domain, Versioned) and (not isinstance(domain.version, str) or not domain.version):
        _fail("optional members", f"version must be a non-empty string, got {domain.version!r}")
    state = domain.initial_state()
    if implements(domain, EpisodeEnd) and not isinstance(domain.is_done(state), bool | np.bool_):
        _fail("optional members", "is_done(state) must return a bool")
    if implements(domain, HasPlanningDefaults):
        defaults = domain.planning_defaults
        if not isinstance(defaults, PlanningDefaults):
            _fail("optional members", "planning_defaults must be an egta_core.contracts.PlanningDefaults")
        numbers = [defaults.k, defaults.horizon, *defaults.steps_per_role.values()]
        if not all(isinstance(v, int) and v >= 1 for v in numbers):
            _fail("optional members", f"planning_defaults must hold whole numbers >= 1, got {defaults}")
        unknown = set(defaults.steps_per_role) - {"game", "closed-loop", "open-loop", "random"}
        if unknown:
            _fail("optional members", f"planning_defaults.steps_per_role has unknown uses {sorted(unknown)}")
    factory = type(domain)
    if implements(factory, DescribesParameters):
        info = list(factory.parameter_info())
        if not all(isinstance(p, ParameterInfo) for p in info):
            _fail("optional members", "parameter_info() must return egta_core.contracts.ParameterInfo items")
        names = [p.name for p in info]
        if len(set(names)) != len(names):
            _fail("optional members", f"parameter_info() repeats names: {names}")


def check_domain_writes_episodes(domain) -> None:
    """``write_episode`` (the domain's own, else the core's) writes files and a valid summary for a short episode."""
    import tempfile
    from pathlib import Path

    from egta_core.planning.episode import run_episode
    from egta_core.planning.episode_files import write_episode

    if domain.simulator is None:
        return  # profile-level domains cannot run episodes
    providers = [lambda state, step: 0 for _ in domain.roles]
    episode = run_episode(domain, providers, horizon=3, steps_per_role=1)
    with tempfile.TemporaryDirectory() as folder:
        try:
            summary = write_episode(domain, episode, Path(folder), title="conformance", gif=False)
        except EgtaError as error:
            _fail("episode files", str(error))
        if not any(Path(folder).iterdir()):
            _fail("episode files", "write_episode wrote no file")
    if len(summary["player_costs"]) != len(domain.roles):
        _fail("episode files", "summary player_costs has the wrong length")


DOMAIN_CHECKS = (
    check_domain_members,
    check_domain_cache_key,
    check_domain_optional_members,
    check_domain_writes_episodes,
)


def check_domain(domain) -> None:
    """Run every simulator check if the domain has a batch simulator, then every domain check (so a
    simulator's shape bug is reported as such, before the episode check trips over it)."""
    if domain.simulator is not None:
        check_simulator(domain)
    for check in DOMAIN_CHECKS:
        check(domain)


# --------------------------------------------------------------------- solvers
def reference_games() -> list[MetaGame]:
    """Small games every solver is checked on (costs): 2-player ones, a 3-player one, an asymmetric one."""
    rng = np.random.default_rng(20261212)
    pd = MetaGame(
        np.array([[[1, 1], [3, 0]], [[0, 3], [2, 2]]], float), [["C", "D"], ["C", "D"]], title="prisoner's dilemma"
    )
    pennies = np.array([[1, -1], [-1, 1]], float)
    mp = MetaGame(np.stack([-pennies, pennies], axis=-1), title="matching pennies")
    asymmetric = MetaGame(rng.normal(size=(3, 5, 2)).round(2), title="random 3x5")
    three = MetaGame(rng.normal(size=(2, 3, 2, 3)).round(2), title="random 2x3x2")
    return [pd, mp, asymmetric, three]


def _validate_output(solver, game: MetaGame, output) -> None:
    if not isinstance(output, SolverOutput):
        _fail("valid profiles", f"solve returned {type(output).__name__}, not egta_core.solving.SolverOutput")
    for profile in output.all_profiles(game.shape):
        if len(profile) != game.num_players:
            _fail(
                "valid profiles", f"a profile has {len(profile)} entries for {game.num_players} players ({game.title})"
            )
        for i, (mix, size) in enumerate(zip(profile, game.shape, strict=True)):
            mix = np.asarray(mix, dtype=float)
            if mix.shape != (size,) or not np.isfinite(mix).all() or (mix < -1e-9).any() or abs(mix.sum() - 1) > 1e-6:
                _fail(
                    "valid profiles",
                    f"player {i + 1}'s strategy {mix.tolist()} is not a distribution over "
                    f"{size} strategies ({game.title})",
                )


def check_solver_attributes(solver) -> None:
    """``name``, ``summary``, ``requirement`` strings, a boolean ``checks_deadline``, ``supports`` and ``solve``."""
    for attribute in ("name", "summary", "requirement"):
        if not isinstance(getattr(solver, attribute, None), str) or not getattr(solver, attribute):
            _fail("attributes", f"solver.{attribute} must be a non-empty string")
    if not isinstance(getattr(solver, "checks_deadline", None), bool):
        _fail("attributes", "solver.checks_deadline must be True or False")
    for method in ("supports", "solve"):
        if not callable(getattr(solver, method, None)):
            _fail("attributes", f"solver.{method} must be callable")


def check_solver_supports_is_boolean(solver) -> None:
    """``supports(game)`` answers True or False for every reference game."""
    for game in reference_games():
        answer = solver.supports(game)
        if not isinstance(answer, bool | np.bool_):
            _fail("supports()", f"supports() returned {answer!r} for {game.title}, not a bool")


def check_solver_valid_profiles(solver) -> None:
    """On every reference game it supports, each returned profile is a distribution per player."""
    for game in reference_games():
        if solver.supports(game):
            _validate_output(solver, game, solver.solve(game, seed=0, deadline=time.monotonic() + 30))


def check_solver_deterministic_under_seed(solver) -> None:
    """The same seed gives the same profiles."""
    for game in reference_games():
        if not solver.supports(game):
            continue
        first = solver.solve(game, seed=7, deadline=None)
        second = solver.solve(game, seed=7, deadline=None)
        ones, twos = first.all_profiles(game.shape), second.all_profiles(game.shape)
        same = len(ones) == len(twos) and all(
            all(np.array_equal(np.asarray(a), np.asarray(b)) for a, b in zip(p, q, strict=True))
            for p, q in zip(ones, twos, strict=True)
        )
        if not same:
            _fail("determinism under a seed", f"two solves with seed 7 differ on {game.title}")


def check_solver_supports_honoured(solver) -> None:
    """A supported game is solved without an error; an unsupported one is reported as unsupported."""
    for game in reference_games():
        result = run_solver(solver, game, seed=0, time_limit=60)
        if solver.supports(game) and result.status in ("unsupported", "error"):
            _fail(
                "supports() honoured",
                f"supports() says yes for {game.title} but solving gave {result.status}: {result.message}",
            )
        if not solver.supports(game) and result.status != "unsupported":
            _fail("supports() honoured", f"unsupported game {game.title} gave status {result.status}")


def check_solver_refuses_incomplete_games(solver) -> None:
    """``solve`` on a game with missing profiles raises an egtakit error, not a numpy one."""
    costs = np.array([[[1, 1], [3, 0]], [[0, 3], [np.nan, np.nan]]])
    game = MetaGame(costs, title="incomplete")
    if not solver.supports(game):
        return
    try:
        solver.solve(game, seed=0, deadline=None)
    except EgtaError:
        return
    except Exception as error:
        _fail("errors of our own types", f"an incomplete game raised {type(error).__name__}: {error}")
    _fail("errors of our own types", "an incomplete game was solved instead of refused")


def check_solver_respects_deadline(solver) -> None:
    """With ``checks_deadline``, a deadline already past makes ``solve`` return within 2 s."""
    if not solver.checks_deadline:
        return
    # A small 2-player game: every solver accepts it, so no solver skips this check.
    game = MetaGame(np.random.default_rng(3).normal(size=(8, 8, 2)), title="random 8x8")
    if not solver.supports(game):
        _fail("deadline", "the deadline check's 2-player 8x8 game is refused by supports()")
    start = time.perf_counter()
    output = solver.solve(game, seed=0, deadline=time.monotonic() - 1)
    if time.perf_counter() - start > 2.0:
        _fail("deadline", f"solve took {time.perf_counter() - start:.1f} s past a deadline already gone")
    _validate_output(solver, game, output)


def check_solver_solves_prisoners_dilemma(solver) -> None:
    """What it calls converged on the prisoner's dilemma is (defect, defect), its only equilibrium.

    A solver of another concept (``solver.concept``) is judged by that concept's gap, and its answer
    must still favour defection: every sensible concept does, and a sign error would not.
    """
    from egta_core.solving.judging import score_profile, solution_concept

    game = reference_games()[0]
    if not solver.supports(game):
        return
    output = solver.solve(game, seed=0, deadline=time.monotonic() + 60)
    if not output.converged:
        return
    concept = solution_concept(solver)
    nash = concept.name == "nash"
    for profile in output.all_profiles(game.shape):
        scored = score_profile(game, profile, concept)
        off = scored.regret if nash else scored.concept_gap
        if off > 1e-6 or scored.pure_profile() != (1, 1):
            measure = "regret" if nash else f"{concept.name} gap"
            _fail(
                "prisoner's dilemma",
                f"claims convergence at {[np.round(p, 3).tolist() for p in profile]} "
                f"({measure} {off:.3g}); the only equilibrium is (D, D) — a "
                "cost/payoff sign error?",
            )
    for joint in getattr(output, "joint", []):
        if np.unravel_index(int(np.argmax(joint)), game.shape) != (1, 1) or concept.gap(game, joint) > 1e-6:
            _fail("prisoner's dilemma", f"claims a joint distribution {np.round(joint, 3).tolist()} not on (D, D)")


SOLVER_CHECKS: tuple[Callable, ...] = (
    check_solver_attributes,
    check_solver_supports_is_boolean,
    check_solver_valid_profiles,
    check_solver_deterministic_under_seed,
    check_solver_supports_honoured,
    check_solver_refuses_incomplete_games,
    check_solver_respects_deadline,
    check_solver_solves_prisoners_dilemma,
)


def check_solver(solver) -> None:
    """Run every solver check."""
    for check in SOLVER_CHECKS:
        check(solver)


# ---------------------------------------------------------------- pytest helper
def plugin_checks(item) -> list[tuple[str, Callable]]:
    """``(check name, check)`` pairs for a solver, a domain or a :class:`SimulatorCase`."""
    from egta_core.contracts import Domain, implements

    if isinstance(item, SimulatorCase) or implements(item, Domain):

        def bind(check):
            return functools.wraps(check)(lambda plugin, check=check: check(_simulator_case(plugin)))

        domain_checks = [] if isinstance(item, SimulatorCase) else [(c.__name__, c) for c in DOMAIN_CHECKS]
        if isinstance(item, SimulatorCase) or item.simulator is not None:
            _simulator_case(item)  # fail early if the item cannot be checked
            return [(c.__name__, bind(c)) for c in SIMULATOR_CHECKS] + domain_checks
        return domain_checks
    if hasattr(item, "solve") and hasattr(item, "supports"):
        return [(c.__name__, c) for c in SOLVER_CHECKS]
    raise EgtaError(f"{item!r} is neither a solver nor a domain")


def _plugin_id(item) -> str:
    if isinstance(item, SimulatorCase):
        return item.name or type(item.simulator).__name__
    return getattr(item, "name", None) or type(item).__name__


def parametrize_with_checks(items: Sequence):
    """A ``pytest.mark.parametrize("plugin, check", ...)`` over every check of every item."""
    import pytest

    parameters, ids = [], []
    for item in items:
        for name, check in plugin_checks(item):
            parameters.append((item, check))
            ids.append(f"{_plugin_id(item)}-{name}")
    return pytest.mark.parametrize("plugin, check", parameters, ids=ids)
