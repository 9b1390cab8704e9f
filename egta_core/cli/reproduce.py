"""``egta reproduce``: run the experiment a domain provides (by default, the paper's case study)."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any

from egta_core.cli.common import (
    DEFAULT_PLAN_SOLVER,
    EXIT_OK,
    FORMATTER,
    SOLVER_HELP,
    count,
    default_workers,
    notes_for_domain,
    parameters,
    parse_player_counts,
    prepare_output_folder,
    solver_factory,
    utility_option,
)
from egta_core.errors import EgtaError
from egta_core.plugins.options import accepted_options

#: What a run leaves in its folder: the files it wrote, so the next run into the folder removes exactly those.
MANIFEST = "egta-run.json"

if TYPE_CHECKING:
    from egta_core.plugins.host import PluginHost


def add_parser(commands: argparse._SubParsersAction) -> None:
    """Add ``reproduce`` to the ``egta`` parser."""
    reproduce = commands.add_parser(
        "reproduce",
        help="run a domain's experiment (default: the paper's case study), with its tables and figures",
        description="Run the experiment a domain provides. The default domain is the one that registers the "
        "paper's case study (registered with experiment=True by egtakit). The case study runs every method "
        "(random roles every 5 and 33 steps over N seeds, the four static role pairs, open-loop and closed-loop "
        "planning with and without the cost-to-go, and with the paper's replicator dynamics) on the paper's "
        "scenario (DIR/costs.md, the paper's numbers beside ours, and each run's files and figures) and on a "
        "seeded suite of M scenarios (DIR/suite.md and suite.csv: means with 95 % confidence intervals, one "
        "CSV row per scenario, method and seed), counts the paper's claims (DIR/claims.md), and checks which "
        "survive a ±20 % change of each parameter (DIR/sensitivity.png).",
        epilog="examples:\n  egta reproduce --out results\n  egta reproduce --scenarios 200 --workers 4 --no-gif\n"
        "  egta reproduce --scenarios 0 --seeds 8   (the paper's scenario only)\n"
        "  egta reproduce DOMAIN --param NAME=VALUE --out results-2\n"
        "  egta reproduce --robots 2,4,6,8,10 --out teams   (N-robot teams against assignment baselines)",
        formatter_class=FORMATTER,
    )
    reproduce.add_argument(
        "domain", nargs="?", metavar="DOMAIN", help="a domain that provides an experiment (default: see above)"
    )
    reproduce.add_argument(
        "--out", type=Path, default=Path("results"), metavar="DIR", help="output folder (default: results)"
    )
    reproduce.add_argument(
        "--seeds",
        type=count(1),
        default=20,
        metavar="N",
        help="random-baseline runs on the paper's scenario, and seed pairs for its coordination count (default: 20)",
    )
    reproduce.add_argument(
        "--solver",
        default=DEFAULT_PLAN_SOLVER,
        metavar="NAME",
        help=f"{SOLVER_HELP} (default: {DEFAULT_PLAN_SOLVER})",
    )
    reproduce.add_argument(
        "--param", action="append", default=[], metavar="NAME=VALUE", help="override a domain parameter"
    )
    reproduce.add_argument(
        "--scenarios",
        type=count(0),
        default=None,
        metavar="M",
        help="size of the seeded scenario suite run besides the paper's scenario; 0: none "
        "(default: the domain's, 50 for the case study)",
    )
    reproduce.add_argument(
        "--workers",
        type=count(1),
        default=None,
        metavar="N",
        help="processes for the suite (default: the CPUs this process may use, at most 4)",
    )
    reproduce.add_argument(
        "--world-draws",
        type=count(0),
        default=None,
        metavar="D",
        help="noise draws per scenario of the worlds that are not the robots' model (noisy humans the robots do "
        "not model; humans that do not yield): the planners and the reference in each, paired in DIR/suite.md "
        "(or teams.md); 0: none (default: the domain's, 5 for the suite, 0 for --robots)",
    )
    reproduce.add_argument("--no-gif", action="store_true", help="skip the animations (faster)")
    utility_option(
        reproduce,
        "the planners' utility design (see 'egta plan --help'): own, the paper's (default); team, every "
        "robot the team objective J; marginal, its contribution to J. A domain's experiment must take it",
    )
    reproduce.add_argument(
        "--force",
        action="store_true",
        help="write into a folder that holds files of its own (by default refused; a folder of an earlier egta "
        f"reproduce run, with its {MANIFEST}, is cleared of that run's files first)",
    )
    reproduce.add_argument(
        "--robots",
        metavar="N[,N...]",
        help="run the team experiment instead: every method on --scenarios M scenarios (default: the domain's, 50 "
        "for the case study) for each team size N (DIR/teams.md, teams.csv, team_cost.png, replan_time.png)",
    )
    reproduce.set_defaults(run=run, plugins=True)


def run(args: argparse.Namespace, host: PluginHost) -> int:
    """``egta reproduce``; the exit status."""
    from egta_core.contracts import Experiment, ScenarioSuite, TeamExperiment, implements

    name = args.domain or _experiment_domain(host)
    domain = host.domain(name, **parameters(args.param))
    if args.robots is not None and not implements(domain, TeamExperiment):
        raise EgtaError(f"domain {name!r} runs no team experiment: --robots does not apply")
    if not implements(domain, Experiment):
        raise EgtaError(f"domain {name!r} provides no experiment (it has no reproduce method)")
    if args.robots is not None:
        if args.utility != "own":
            raise EgtaError("--utility does not apply to --robots: the team run compares the designs itself")
        return _teams(host, domain, name, args)
    experiment: Experiment = domain
    suite: dict[str, int] = {}
    if implements(domain, ScenarioSuite):
        scenarios = domain.default_scenarios if args.scenarios is None else args.scenarios
        suite = {"scenarios": scenarios, "workers": args.workers or default_workers()}
    elif args.scenarios is not None or args.workers is not None:
        raise EgtaError(f"domain {name!r} runs no scenario suite: --scenarios and --workers do not apply")
    out = prepare_output_folder(args.out)
    make_solver = solver_factory(host, args.solver)
    notes_for_domain(host, name)
    kept = claim_folder(out, force=args.force)
    options: dict[str, Any] = dict(suite)
    if args.utility != "own":
        accepted = accepted_options(experiment.reproduce)
        if accepted is not None and "utility" not in accepted:
            raise EgtaError(f"domain {name!r}'s experiment takes no utility design: --utility does not apply")
        options["utility"] = args.utility
    if args.world_draws is not None:
        accepted = accepted_options(experiment.reproduce)
        if accepted is not None and "world_draws" not in accepted:
            raise EgtaError(f"domain {name!r}'s experiment runs no other worlds: --world-draws does not apply")
        options["world_draws"] = args.world_draws
    started = time.perf_counter()
    experiment.reproduce(make_solver, out, seeds=args.seeds, gif=not args.no_gif, **options)
    settings = {"domain": name, "seeds": args.seeds, **options}
    write_manifest(out, kept, args, seconds=time.perf_counter() - started, settings=settings)
    table = out / "costs.md"
    if table.exists():
        print(table.read_text(encoding="utf-8"))
    return EXIT_OK


def _experiment_domain(host: PluginHost) -> str:
    """The domain ``egta reproduce`` runs when none is named: the one registered with ``experiment=True``."""
    marked = [e for e in host.domains if e.metadata.get("experiment")]
    if not marked:
        raise EgtaError("no installed domain provides an experiment; name one: egta reproduce DOMAIN")
    own = [e for e in marked if e.distribution == "egtakit"]
    if len(own) == 1:
        return own[0].name
    if len(marked) == 1:
        return marked[0].name
    raise EgtaError("several domains provide experiments: " + ", ".join(e.name for e in marked) + "; name one")


def _teams(host: PluginHost, domain: object, name: str, args: argparse.Namespace) -> int:
    from egta_core.contracts import TeamExperiment, implements

    if not implements(domain, TeamExperiment):
        raise EgtaError(f"domain {name!r} runs no team experiment: --robots does not apply")
    robots = parse_player_counts(args.robots, "--robots")
    out = prepare_output_folder(args.out)
    notes_for_domain(host, name)
    kept = claim_folder(out, force=args.force)
    options: dict[str, Any] = {}
    if args.world_draws is not None:
        accepted = accepted_options(domain.reproduce_teams)
        if accepted is not None and "world_draws" not in accepted:
            raise EgtaError(f"domain {name!r}'s team run runs no other worlds: --world-draws does not apply")
        options["world_draws"] = args.world_draws
    started = time.perf_counter()
    workers = args.workers or default_workers()
    domain.reproduce_teams(out, robots=robots, scenarios=args.scenarios, workers=workers, **options)
    scenarios = args.scenarios if args.scenarios is not None else "the domain's default"
    settings = {"domain": name, "robots": list(robots), "scenarios": scenarios, "workers": workers, **options}
    write_manifest(out, kept, args, seconds=time.perf_counter() - started, settings=settings)
    table = out / "teams.md"
    if table.exists():
        print(table.read_text(encoding="utf-8"))
    return EXIT_OK


def _files(folder: Path) -> set[str]:
    return {str(p.relative_to(folder)) for p in folder.rglob("*") if p.is_file() or p.is_symlink()}


def claim_folder(out: Path, *, force: bool) -> set[str]:
    """Make ``out`` ready for a run, so two runs' files never mix; returns the files that are not the run's.

    A folder of an earlier run (it holds :data:`MANIFEST`) loses that run's files first — a longer run's
    extra seeds, a GIF the new ``--no-gif`` run would not write; anything else in it stays. A folder with
    other files is refused (exit 2) unless ``force``, which keeps them and writes beside them.
    """
    manifest = out / MANIFEST
    if manifest.exists():
        try:
            owned = json.loads(manifest.read_text(encoding="utf-8"))["files"]
        except (OSError, ValueError, KeyError, TypeError) as error:
            raise EgtaError(
                f"--out {out}: {MANIFEST} cannot be read ({error}); remove the folder or the file"
            ) from None
        removed = 0
        for relative in owned:
            target = (out / relative).resolve()
            if out.resolve() in target.parents and (target.is_file() or target.is_symlink()):
                target.unlink()
                removed += 1
        for folder in sorted((p for p in out.rglob("*") if p.is_dir()), key=lambda p: -len(p.parts)):
            if not any(folder.iterdir()):
                folder.rmdir()  # what the run's files left empty
        manifest.unlink()
        print(f"egta: {out}: removed the {removed} files of the run that wrote it", file=sys.stderr)
    elif any(out.iterdir()) and not force:
        raise EgtaError(
            f"--out {out}: the folder holds files that no egta reproduce run wrote; give an empty or new folder, "
            "or --force to write beside them"
        )
    return _files(out)


def write_manifest(
    out: Path,
    kept: set[str],
    args: argparse.Namespace,
    *,
    seconds: float | None = None,
    settings: dict[str, Any] | None = None,
) -> None:
    """Record the files this run wrote in ``out`` (:data:`MANIFEST`), atomically, with the command, its
    settings, its wall time and where it ran (for ``egta report``)."""
    import datetime
    import os
    import platform

    from egta_core import __version__
    from egta_core.atomic import write_text_atomic

    written = sorted(_files(out) - kept - {MANIFEST})
    command = ["egta", *sys.argv[1:]] if sys.argv and sys.argv[0].endswith("egta") else ["egta", "reproduce"]
    record: dict[str, Any] = {"command": command, "files": written}
    if settings is not None:
        record["settings"] = dict(settings)
    if seconds is not None:
        record["seconds"] = round(seconds, 3)
    record["finished"] = datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds")
    record["machine"] = {
        "egtakit": __version__,
        "python": platform.python_version(),
        "cores": os.cpu_count(),
        "platform": platform.platform(terse=True),
    }
    write_text_atomic(out / MANIFEST, json.dumps(record, indent=1) + "\n")
