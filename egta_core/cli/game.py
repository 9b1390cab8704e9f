"""``egta game``: build a domain's meta-game of role sequences and write it to a file."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING

from egta_core.cli.common import (
    EXIT_INCOMPLETE,
    EXIT_OK,
    FORMATTER,
    cache_options,
    check_output_file,
    count,
    defaults_of,
    domain_options,
    finite,
    open_cache,
    parameters,
    progress_printer,
)
from egta_core.errors import EgtaError
from egta_core.formats.files import SUFFIXES

if TYPE_CHECKING:
    import numpy as np

    from egta_core.contracts import Domain
    from egta_core.plugins.host import PluginHost


def _samples_option(text: str) -> int | str:
    if text.strip() == "auto":
        return "auto"
    return count(1)(text)


def add_parser(commands: argparse._SubParsersAction) -> None:
    """Add ``game`` to the ``egta`` parser."""
    game = commands.add_parser(
        "game",
        help="build the meta-game of role sequences at a domain's initial state",
        description="Simulate every profile of role sequences (k segments of S steps) from the domain's initial "
        "state and write the meta-game (costs) to GAME (.csv, .nfg or .json). Finished work is kept in the "
        "profile cache as it goes, so a killed build resumes. Profiles that fail for good are reported by label "
        "and left out (exit status 1).",
        epilog="examples (DOMAIN: a name from 'egta domains'):\n  egta game DOMAIN -o game.nfg\n"
        "  egta game DOMAIN --k 3 --steps-per-role 33 --workers 2 -o game.json",
        formatter_class=FORMATTER,
    )
    domain_options(game)
    game.add_argument("-o", "--output", required=True, metavar="GAME", help="output file: " + ", ".join(SUFFIXES))
    game.add_argument(
        "--samples",
        type=_samples_option,
        default=1,
        metavar="N|auto",
        help="a noisy domain: simulate every profile N times, each sample one seeded noise realization shared by "
        "all profiles (common random numbers); the game holds the means and every sample (default: 1). auto: "
        "sample adaptively until the selected pure profile's regret is certified <= --epsilon (95 %%, t-intervals on "
        "each deviator's gain over paired samples, in which the shared noise cancels) or --budget samples are spent",
    )
    game.add_argument(
        "--epsilon",
        type=finite("--epsilon", positive=True),
        metavar="E",
        help="with --samples auto: the regret to certify",
    )
    game.add_argument(
        "--budget", type=count(1), metavar="B", help="with --samples auto: the most samples to draw (default: 100000)"
    )
    game.add_argument("--seed", type=count(0), default=0, help="seed of the samples' noise (default: 0)")
    game.add_argument(
        "--profiles",
        type=Path,
        metavar="FILE",
        help="simulate only the profiles FILE lists, every other one left missing: a count-column .csv such "
        "as 'egta reduce GAME --needed' writes (one role of all the players, each count profile simulated once, "
        "players taking its strategies in order); then 'egta reduce' the result",
    )
    cache_options(game)
    scale = game.add_argument_group("scale and faults")
    scale.add_argument("--workers", type=count(1), metavar="N", help="run work units in a local pool of N processes")
    scale.add_argument(
        "--dask-local", type=count(1), metavar="N", help="start a Dask LocalCluster of N workers (needs egtakit[dask])"
    )
    scale.add_argument("--scheduler", metavar="ADDRESS", help="use the Dask scheduler at ADDRESS (needs egtakit[dask])")
    scale.add_argument(
        "--unit-size",
        "--batch-size",
        dest="unit_size",
        type=count(1),
        metavar="N",
        help="profiles per unit of work (whole sub-trees of the prefix tree; default: 4096 in process, "
        "else 4 units per worker)",
    )
    scale.add_argument(
        "--retries", type=count(0), default=2, metavar="N", help="extra attempts for a failed profile (default: 2)"
    )
    scale.add_argument(
        "--force", action="store_true", help="build even beyond 10 million profiles (EGTA_MAX_BUILD_PROFILES)"
    )
    game.set_defaults(run=run, plugins=True)


def run(args: argparse.Namespace, host: PluginHost) -> int:
    """``egta game``; the exit status (1 when profiles failed for good)."""
    from egta_core.building.builder import build_domain_game
    from egta_core.building.executors import open_executor
    from egta_core.contracts import Closeable, HasEvaluator, implements
    from egta_core.formats import save_game

    output = check_output_file(args.output)
    domain: Domain = host.domain(args.domain, **parameters(args.param))
    defaults = defaults_of(domain)
    k = args.k or defaults.k
    steps = args.steps_per_role or defaults.steps_for("game")
    if args.samples == "auto":
        if args.profiles is not None:
            raise EgtaError("--profiles and --samples auto do not go together (auto chooses the profiles itself)")
        return _run_adaptive(domain, args, output, k, steps)
    if args.epsilon is not None or args.budget is not None:
        raise EgtaError("--epsilon and --budget go with --samples auto")
    wanted = None if args.profiles is None else read_profile_list(args.profiles, domain, k)
    if wanted is not None and output.suffix.lower() == ".nfg":
        raise EgtaError(f"{output}: --profiles leaves the other profiles missing, which .nfg cannot hold; use .json")
    cache = open_cache(args)
    start = time.perf_counter()
    with open_executor(args.workers, args.dask_local, args.scheduler) as chosen:
        try:
            game, report = build_domain_game(
                domain,
                k=k,
                steps_per_role=steps,
                cache=cache,
                executor=chosen.executor,
                parallelism=chosen.workers,
                unit_size=args.unit_size,
                retries=args.retries,
                progress=progress_printer(args.domain, always=chosen.executor is not None),
                force=args.force,
                samples=args.samples,
                seed=args.seed,
                profiles=wanted,
            )
        finally:
            if implements(domain, HasEvaluator) and implements(domain.evaluator, Closeable):
                domain.evaluator.close()
    if not game.is_complete and output.suffix.lower() == ".nfg":
        for label, message in report.failed.items():
            print(f"egta: failed profile {label}: {message}", file=sys.stderr)
        raise EgtaError(
            f"{output}: {len(report.failed)} profiles failed and .nfg cannot hold missing profiles; "
            "nothing was written (the finished profiles are in the cache: rerun with -o GAME.json or .csv)"
        )
    save_game(game, output)
    print(f"wrote {output}: {game!r}; {report.summary()}; {time.perf_counter() - start:.3f} s", file=sys.stderr)
    if report.failed:
        for label, message in report.failed.items():
            print(f"egta: failed profile {label}: {message}", file=sys.stderr)
        print(
            f"egta: {len(report.failed)} profiles failed after {args.retries} retries; the game is marked incomplete",
            file=sys.stderr,
        )
        return EXIT_INCOMPLETE
    return EXIT_OK


def read_profile_list(path: Path, domain: Domain, k: int) -> np.ndarray:
    """The game profiles ``(P, N)`` a count-column CSV lists (``egta reduce --needed``'s output).

    The file has one role, of all the domain's players, whose strategies are the domain's role sequences
    (``leader>follower``); each row's counts become one profile, players taking its strategies in order.
    Errors name the file, row and column.
    """
    import csv

    import numpy as np

    from egta_core.building.builder import sequence_labels
    from egta_core.errors import GameFormatError
    from egta_core.formats.files import read_utf8
    from egta_core.formats.rs_table import COUNT_PREFIX

    source = str(path)
    labels = [tuple(sequence_labels(r, k)) for r in domain.roles]
    if len(set(labels)) != 1:
        raise EgtaError(
            f"--profiles: domain {domain.name!r}'s players have different strategies, so count profiles do not "
            "name game profiles (it needs interchangeable players)"
        )
    strategies = {label: index for index, label in enumerate(labels[0])}
    lines = list(csv.reader(read_utf8(path, byte_order_mark=True).splitlines()))
    if not lines:
        raise GameFormatError("the file is empty: no header", source=source)
    header = lines[0]
    columns = [(j, h) for j, h in enumerate(header) if h.startswith(COUNT_PREFIX)]
    roles = {h[len(COUNT_PREFIX) :].split(":", 1)[0] for _, h in columns}
    if not columns or len(roles) != 1:
        raise GameFormatError(
            f"expected count:<role>:<strategy> columns of one role, found roles {sorted(roles) or 'none'}",
            source=source,
        )
    indices = []
    for j, h in columns:
        label = h[len(COUNT_PREFIX) :].split(":", 1)[1] if ":" in h[len(COUNT_PREFIX) :] else ""
        if label not in strategies:
            raise GameFormatError(
                f"column {h!r}: {label!r} is not a strategy of {domain.name!r} with k={k} "
                f"(its strategies: {', '.join(list(strategies)[:4])}, ...)",
                source=source,
            )
        indices.append((j, strategies[label]))
    players = len(domain.roles)
    profiles = []
    for number, row in enumerate(lines[1:], start=2):
        if not row:
            continue
        seats: list[int] = []
        for j, strategy in indices:
            text = row[j].strip() if j < len(row) else ""
            if not text.isdigit():
                raise GameFormatError(
                    f"count {text!r} is not a whole number", source=source, row=number, column=header[j]
                )
            if int(text) > players:
                raise GameFormatError(
                    f"count {text[:20]} is more than {domain.name!r}'s {players} players",
                    source=source,
                    row=number,
                    column=header[j],
                )
            seats += [strategy] * int(text)
        if len(seats) != players:
            raise GameFormatError(
                f"the counts add up to {len(seats)} players; {domain.name!r} has {players}", source=source, row=number
            )
        profiles.append(sorted(seats))
    if not profiles:
        raise GameFormatError("no profiles listed", source=source)
    return np.array(profiles, dtype=np.int64)


def _run_adaptive(domain: Domain, args: argparse.Namespace, output: Path, k: int, steps: int) -> int:
    from egta_core.building.adaptive_sampling import adaptive_domain_game
    from egta_core.formats import save_game

    if args.epsilon is None:
        raise EgtaError("--samples auto needs --epsilon E (the regret to certify)")
    start = time.perf_counter()
    game, report = adaptive_domain_game(
        domain,
        domain.initial_state(),
        k=k,
        steps_per_role=steps,
        epsilon=args.epsilon,
        budget=args.budget or 100_000,
        seed=args.seed,
        cache=open_cache(args),
    )
    save_game(game, output)
    chosen = game.profile_label(report.candidate)
    verdict = "certified" if report.certified else "NOT certified (budget spent)"
    print(
        f"wrote {output}: {game!r}; {report.samples} samples in {report.rounds} rounds "
        f"(+ {report.completion} to complete the table); {chosen}: regret "
        f"{report.regret:.3g}, at most {report.regret_upper:.3g} with 95 % confidence ({verdict} <= {args.epsilon:g}); "
        f"{time.perf_counter() - start:.3f} s",
        file=sys.stderr,
    )
    return EXIT_OK if report.certified else EXIT_INCOMPLETE
