"""What every ``egta`` subcommand shares: exit codes, option types, output paths, tables, progress.

A light module (no plugin host, pandas or scipy): the parser is built from it before any command runs.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from egta_core.atomic import check_name_length, check_writable
from egta_core.errors import EgtaError, GameFormatError
from egta_core.formats.files import SUFFIXES

if TYPE_CHECKING:
    import numpy as np

    from egta_core.contracts import PlanningDefaults
    from egta_core.plugins.host import PluginHost
    from egta_core.solving.contract import Solver

EXIT_OK = 0
EXIT_INCOMPLETE = 1
EXIT_USER_ERROR = 2
EXIT_PLUGIN_BUG = 3
#: The solver ``egta plan`` and ``egta reproduce`` use by default.
DEFAULT_PLAN_SOLVER = "pure-or-least-regret"
#: How subcommands format their ``--help``.
FORMATTER = argparse.RawDescriptionHelpFormatter

SOLVER_HELP = (
    "NAME or NAME:key=value,... with options of the solver's factory, e.g. "
    "replicator-dynamics:max_iterations=5000,tolerance=1e-9"
)


class Parser(argparse.ArgumentParser):
    """argparse's own errors: exit 2, one line and the usage."""

    def error(self, message: str) -> Any:
        self.print_usage(sys.stderr)
        self.exit(EXIT_USER_ERROR, f"egta: error: {message}\n")


# ------------------------------------------------------------------------ option types
def count(minimum: int) -> Callable[[str], int]:
    """A parser of whole numbers ``>= minimum``."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"must be at least {minimum}, got {value}")
        return value

    parse.__name__ = "whole number"
    return parse


def finite(what: str, *, positive: bool) -> Callable[[str], float]:
    """A parser of finite numbers ``> 0`` (``positive``) or ``>= 0``; NaN and infinities refused."""
    bound = "> 0" if positive else ">= 0"

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {what}, got {text!r}") from None
        if not math.isfinite(value) or value < 0 or (positive and value == 0):
            raise argparse.ArgumentTypeError(f"must be {what} {bound} (finite), got {text!r}")
        return value

    parse.__name__ = what
    return parse


seconds = finite("a number of seconds", positive=True)
tolerance = finite("a number", positive=False)


def cache_options(sub: argparse.ArgumentParser) -> None:
    """``--cache PATH`` / ``--no-cache``, for the commands that simulate."""
    group = sub.add_mutually_exclusive_group()
    group.add_argument(
        "--cache",
        type=Path,
        metavar="PATH",
        help="SQLite profile cache (default: $EGTA_CACHE_DIR or ~/.cache/egtakit/profiles.sqlite)",
    )
    group.add_argument("--no-cache", action="store_true", help="do not read or write a persistent cache")


def domain_options(sub: argparse.ArgumentParser) -> None:
    """``DOMAIN``, ``--k``, ``--steps-per-role`` and ``--param``, for the commands that run a domain."""
    sub.add_argument("domain", metavar="DOMAIN", help="a registered domain (see 'egta domains')")
    sub.add_argument("--k", type=count(1), help="role switches looked ahead (default: the domain's)")
    sub.add_argument(
        "--steps-per-role",
        type=count(1),
        metavar="S",
        help="steps each role is held, T_rs (default: the domain's)",
    )
    sub.add_argument(
        "--param",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="override a domain parameter (repeatable); 'egta domains --params DOMAIN' lists them",
    )


#: The planners' utility designs, as the command line spells them (``egta_core.planning.utilities.UTILITIES``,
#: kept here so that building the parser imports no numerical code; a test checks they agree).
UTILITY_CHOICES = ("own", "team", "marginal")


def utility_option(sub: argparse.ArgumentParser, help_text: str) -> None:
    """``--utility own|team|marginal`` (default ``own``, the paper's), for the commands that plan."""
    sub.add_argument("--utility", choices=list(UTILITY_CHOICES), default="own", help=help_text)


# ------------------------------------------------------------------------ output paths
def check_output_file(path: str | Path) -> Path:
    """Refuse, before any work, an output file that cannot be written: bad suffix, a folder, no parent folder."""
    path = Path(path)
    if path.suffix.lower() not in SUFFIXES:
        raise GameFormatError(
            f"unknown file type {path.suffix or '(no suffix)'!r}; use one of {', '.join(SUFFIXES)}", source=str(path)
        )
    try:
        return _check_output_location(path)
    except OSError as error:
        raise EgtaError(f"{path}: cannot be written ({error.strerror or error})") from None


def _check_output_location(path: Path) -> Path:
    check_name_length(path)
    if path.is_dir():
        raise EgtaError(f"{path}: is a folder; give a file name")
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.is_dir():
        raise EgtaError(f"{path}: the folder {parent} does not exist (create it first)")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise EgtaError(f"{path}: the folder {parent} is not writable")
    if path.exists() and not os.access(path, os.W_OK):
        raise EgtaError(f"{path}: exists and is not writable")
    check_writable(path)
    return path


def prepare_output_folder(path: Path) -> Path:
    """Create the output folder now (or refuse in one line), before any work is done."""
    try:
        return _prepare_output_folder(path)
    except OSError as error:
        raise EgtaError(f"--out {path}: cannot be used ({error.strerror or error})") from None


def _prepare_output_folder(path: Path) -> Path:
    check_name_length(path)
    if path.exists() and not path.is_dir():
        raise EgtaError(f"--out {path}: exists and is not a folder")
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise EgtaError(f"--out {path}: cannot create the folder ({error.strerror or error})") from None
    if not os.access(path, os.W_OK | os.X_OK):
        raise EgtaError(f"--out {path}: the folder is not writable")
    try:
        check_writable(path / "egta-run.json")
    except OSError as error:
        raise EgtaError(f"--out {path}: files cannot be written there ({error.strerror or error})") from None
    return path


# ------------------------------------------------------------------------ output
def terminal_width() -> int | None:
    """Columns to fit a table into: the terminal's when stdout is one (or ``$COLUMNS``); ``None`` (no
    limit) when stdout is a file or a pipe, so saved output keeps every character."""
    if os.environ.get("COLUMNS", "").strip().isdigit():
        return max(int(os.environ["COLUMNS"]), 40)
    try:
        if not sys.stdout.isatty():
            return None
        return max(os.get_terminal_size(sys.stdout.fileno()).columns, 40)
    except (OSError, ValueError, AttributeError):
        return None


def table(header: Sequence[str], rows: Sequence[Sequence[object]], *, width: int | None = None, keys: int = 1) -> str:
    """A plain-text table: columns padded to their widest cell, a rule under the header.

    ``width``: fit into that many columns. Cells longer than a third of it (mixtures, summaries) are
    cut, ending in ``~``; if the row is still too wide, the columns are shown in blocks one under
    another, each repeating the first ``keys`` columns (``--format csv`` keeps everything).
    """
    cells = [[str(h) for h in header]] + [[str(c) for c in row] for row in rows]
    widths = [max(len(r[k]) for r in cells) for k in range(len(header))]
    if width is None or _span(widths) <= width:
        return _render(cells, widths, range(len(header)))
    floor = max(12, width // 3)
    while _span(widths) > width:  # cut the widest long column, as far as needed, not below the floor
        widest = max(range(len(widths)), key=lambda k: widths[k])
        if widths[widest] <= floor:
            break
        runner_up = max((w for k, w in enumerate(widths) if k != widest), default=0)
        widths[widest] = max(floor, runner_up, widths[widest] - (_span(widths) - width))
        if widths[widest] == runner_up and runner_up > floor and _span(widths) > width:
            widths[widest] -= 1  # ties: take turns
    if _span(widths) <= width:
        return _render(cells, widths, range(len(header)))
    lead = list(range(min(keys, len(header))))
    blocks, current = [], list(lead)
    for k in range(len(lead), len(header)):
        if len(current) > len(lead) and _span([widths[j] for j in [*current, k]]) > width:
            blocks.append(current)
            current = list(lead)
        current.append(k)
    blocks.append(current)
    return "\n".join(_render(cells, widths, block) for block in blocks)


def fitted_text(text: str) -> str:
    """``text`` wrapped to the terminal's width (continuation lines indented two spaces); as it is in a file."""
    import textwrap

    width = terminal_width()
    return textwrap.fill(text, width, subsequent_indent="  ") if width and len(text) > width else text


def _span(widths: Sequence[int]) -> int:
    return sum(widths) + 2 * (len(widths) - 1)


def _render(cells: list[list[str]], widths: Sequence[int], columns: Sequence[int]) -> str:
    def cut(text: str, w: int) -> str:
        return text if len(text) <= w else text[: w - 1] + "~"

    lines = ["  ".join(cut(row[k], widths[k]).ljust(widths[k]) for k in columns).rstrip() for row in cells]
    lines.insert(1, "  ".join("-" * widths[k] for k in columns))
    return "\n".join(lines) + "\n"


def support_text(strategy: np.ndarray, labels: Sequence[str]) -> str:
    """A mixture as text: its one strategy, or ``p label + q label`` most likely first."""
    import numpy as np

    support = [k for k in np.argsort(-strategy, kind="stable") if strategy[k] > 1e-9]
    if len(support) == 1:
        return labels[support[0]]
    return " + ".join(f"{strategy[k]:.4g} {labels[k]}" for k in support)


def count_text(counts: np.ndarray, labels: Sequence[str]) -> str:
    """A role's count profile as text: ``label xN, ...``."""
    return ", ".join(f"{labels[k]} x{int(c)}" for k, c in enumerate(counts) if c)


def progress_printer(label: str, *, always: bool = False, stream: Any = None) -> Callable[[int, int], None]:
    """Progress on stderr: one updating line on a terminal; whole lines (every 10 %) in a log."""
    stream = stream or sys.stderr
    terminal = hasattr(stream, "isatty") and stream.isatty()
    state = {"shown": False, "last_tenth": -1}

    def progress(done: int, total: int) -> None:
        if not (always or total >= 256 or state["shown"]):
            return
        state["shown"] = True
        text = f"{label}: {done}/{total} profiles"
        if terminal:
            print(f"\r{text}", end="" if done < total else "\n", file=stream, flush=True)
            return
        tenth = 10 if done >= total else (10 * done) // max(total, 1)
        if tenth > state["last_tenth"]:
            state["last_tenth"] = tenth
            print(text, file=stream, flush=True)

    return progress


# ------------------------------------------------------------------------ domains, solvers, caches
def parameters(pairs: Sequence[str]) -> dict[str, str]:
    """``--param NAME=VALUE`` options as a dict; a one-line error for a malformed one."""
    out = {}
    for pair in pairs:
        name, sep, value = pair.partition("=")
        if not sep or not name.strip():
            raise EgtaError(f"--param {pair!r}: expected NAME=VALUE")
        out[name.strip()] = value.strip()
    return out


def parse_player_counts(text: str, option: str) -> list[int]:
    """``"4"`` or ``"2,3"`` as whole numbers >= 1; a one-line error naming the option otherwise."""
    counts = []
    for part in text.split(","):
        part = part.strip()
        if not part.isdigit() or int(part) < 1:
            raise EgtaError(f"{option} {text!r}: give whole numbers >= 1, one per role, comma-separated")
        counts.append(int(part))
    return counts


def defaults_of(domain: object) -> PlanningDefaults:
    """The domain's planning defaults (:class:`~egta_core.contracts.PlanningDefaults`), else the generic ones."""
    from egta_core.contracts import GENERIC_DEFAULTS, HasPlanningDefaults, implements

    return domain.planning_defaults if implements(domain, HasPlanningDefaults) else GENERIC_DEFAULTS


def open_cache(args: argparse.Namespace) -> Any:
    """The SQLite profile cache ``--cache`` names (default: the per-user one); None with ``--no-cache``."""
    from egta_core.building.sqlite_cache import SQLiteCache, default_cache_path

    if getattr(args, "no_cache", False):
        return None
    return SQLiteCache(args.cache or default_cache_path())


def notes_for_domain(host: PluginHost, name: str) -> None:
    """Print, on stderr, what optional packages the domain lacks."""
    from egta_core.plugins.registry import missing_optional

    for line in missing_optional(host.domains.entry(name)):
        print(f"note: {line}", file=sys.stderr)


def solver_factory(host: PluginHost, spec: str) -> Callable[[], Solver]:
    """A factory for ``NAME[:key=value,...]``, checked now (name, option names and values)."""
    from egta_core.plugins.options import convert_options, parse_spec

    name, raw = parse_spec(spec)
    entry = host.solvers.entry(name)
    options = convert_options("solver", name, entry.load_factory(), raw)
    host.solver(name, **options)  # build once now: bad values are the user's error before any work

    def build() -> Solver:
        return host.solver(name, **options)

    return build


def default_workers() -> int:
    """The CPUs this process may run on, at most 4."""
    try:
        available = len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        available = os.cpu_count() or 1
    return max(1, min(4, available))
