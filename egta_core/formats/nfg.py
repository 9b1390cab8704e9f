"""Gambit's ``.nfg`` strategic-form files, both the payoff and the outcome version.

Gambit's numbers are **payoffs** (higher is better); egtakit's are costs. The
reader and the writer convert through :mod:`egta_core.games.convention`, the one place
that knows the sign.

Payoff version::

    NFG 1 R "title" { "P1" "P2" } { 2 2 }
    "optional comment"
    3 2 0 0 0 0 2 3

Outcome version::

    NFG 1 R "title" { "Alice" "Bob" } { { "Top" "Bottom" } { "a" "b" } }
    "optional comment"
    { { "o1" -4, -2 } { "o2" 4 0 } }
    1 2 0 1

Profiles are listed with player 1's strategy varying fastest. In the outcome version
each profile names an outcome by 1-based index, 0 meaning the null outcome (every
player gets 0). Numbers may be integers, decimals, exponents or rationals (``3/4``).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path

import numpy as np

from egta_core.errors import GameFormatError
from egta_core.formats.files import read_utf8
from egta_core.games.convention import costs_from_payoffs, payoffs_from_costs
from egta_core.games.limits import check_game_size
from egta_core.games.metagame import MetaGame

_NUMBER = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?(?:/\d+)?")


@dataclass(frozen=True)
class _Token:
    kind: str  # "string", "number", "{", "}", ",", "word"
    text: str
    line: int


def _tokenize(text: str, source: str) -> list[_Token]:
    tokens: list[_Token] = []
    i, line, n = 0, 1, len(text)
    while i < n:
        ch = text[i]
        if ch == "\n":
            line += 1
            i += 1
        elif ch.isspace():
            i += 1
        elif ch in "{},":
            tokens.append(_Token(ch, ch, line))
            i += 1
        elif ch == '"':
            start_line = line
            i += 1
            chars = []
            while True:
                if i >= n:
                    raise GameFormatError("unterminated string", source=source, row=start_line)
                ch = text[i]
                if ch == "\\" and i + 1 < n:
                    chars.append(text[i + 1])
                    i += 2
                    continue
                if ch == '"':
                    i += 1
                    break
                if ch == "\n":
                    line += 1
                chars.append(ch)
                i += 1
            tokens.append(_Token("string", "".join(chars), start_line))
        else:
            match = _NUMBER.match(text, i)
            end = match.end() if match else i
            if match and (end >= n or text[end].isspace() or text[end] in '{},"'):
                tokens.append(_Token("number", match.group(), line))
                i = end
            else:
                j = i
                while j < n and not text[j].isspace() and text[j] not in '{},"':
                    j += 1
                tokens.append(_Token("word", text[i:j], line))
                i = j
    return tokens


_EXPONENT = re.compile(r"[eE]([+-]?\d+)")
#: Exponents beyond this are refused at once (a float is inf or 0 long before; Fraction would crawl).
MAX_EXPONENT = 400


def parse_number(text: str) -> float:
    """A Gambit number (integer, decimal, exponent or rational) as the nearest float."""
    exponent = _EXPONENT.search(text)
    if exponent and abs(int(exponent.group(1)[:6])) > MAX_EXPONENT:
        raise ValueError(f"exponent out of range (at most {MAX_EXPONENT})")
    if len(text) > 1000:
        raise ValueError("more than 1000 characters")
    try:
        if "/" in text:
            numerator, denominator = text.split("/")
            if int(denominator) == 0:
                raise ZeroDivisionError(text)
            return float(Fraction(Fraction(numerator), int(denominator)))
        return float(text)
    except OverflowError:
        raise ValueError("beyond the range of a float (about 1.8e308)") from None


def _shown(text: str) -> str:
    return repr(text) if len(text) <= 40 else repr(text[:37] + "...")


class _Parser:
    def __init__(self, tokens: list[_Token], source: str) -> None:
        self.tokens = tokens
        self.pos = 0
        self.source = source

    def error(self, message: str, token: _Token | None = None) -> GameFormatError:
        token = token or (self.tokens[self.pos] if self.pos < len(self.tokens) else None)
        line = token.line if token else (self.tokens[-1].line if self.tokens else 1)
        return GameFormatError(message, source=self.source, row=line)

    def peek(self) -> _Token | None:
        return self.tokens[self.pos] if self.pos < len(self.tokens) else None

    def take(self, kind: str, what: str) -> _Token:
        token = self.peek()
        if token is None:
            raise self.error(f"file ends where {what} was expected")
        if token.kind != kind:
            raise self.error(f"expected {what}, found {token.text!r}", token)
        self.pos += 1
        return token

    def number(self, what: str) -> float:
        token = self.take("number", what)
        try:
            value = parse_number(token.text)
        except ZeroDivisionError:
            raise self.error(f"{_shown(token.text)} is not a valid number (it divides by zero)", token) from None
        except ValueError as error:
            reason = str(error) if str(error).startswith(("beyond", "exponent", "more than")) else ""
            raise self.error(
                f"{_shown(token.text)} is not a valid number" + (f" ({reason})" if reason else ""), token
            ) from None
        if not math.isfinite(value):
            raise self.error(f"{token.text!r} is not finite", token)
        return value

    def skip_commas(self) -> None:
        while (token := self.peek()) is not None and token.kind == ",":
            self.pos += 1


def loads_nfg(text: str, *, source: str = "<nfg>") -> MetaGame:
    """Parse the text of a ``.nfg`` file (either version) into a :class:`MetaGame`."""
    tokens = _tokenize(text, source)
    if not tokens:
        raise GameFormatError("the file is empty", source=source)
    p = _Parser(tokens, source)
    head = p.peek()
    if head is None or head.text != "NFG":
        raise p.error("not a Gambit .nfg file: it must start with 'NFG 1 R'")
    p.pos += 1
    version = p.take("number", "the version number 1")
    if version.text != "1":
        raise p.error(f"unsupported .nfg version {version.text!r}; only version 1 exists", version)
    kind = p.take("word", "'R' or 'D'")
    if kind.text not in ("R", "D"):
        raise p.error(f"expected 'R' or 'D' after 'NFG 1', found {kind.text!r}", kind)
    title = p.take("string", "the quoted title").text
    p.take("{", "'{' opening the player list")
    players = []
    while (token := p.peek()) is not None and token.kind == "string":
        players.append(token.text)
        p.pos += 1
    p.take("}", "'}' closing the player list")
    if not players:
        raise p.error("the game has no players")
    p.take("{", "'{' opening the strategy list")
    strategies: list[list[str]] = []
    token = p.peek()
    if token is not None and token.kind == "{":
        for player in players:
            p.take("{", f"'{{' opening the strategies of {player!r}")
            labels = []
            while (token := p.peek()) is not None and token.kind == "string":
                labels.append(token.text)
                p.pos += 1
            p.take("}", f"'}}' closing the strategies of {player!r}")
            if not labels:
                raise p.error(f"player {player!r} has no strategies")
            strategies.append(labels)
    else:
        counts = []
        for player in players:
            count_token = p.take("number", f"the number of strategies of {player!r}")
            if not count_token.text.isdigit() or len(count_token.text) > 12 or int(count_token.text) < 1:
                raise p.error(f"{count_token.text!r} is not a positive strategy count", count_token)
            counts.append(int(count_token.text))
        check_game_size(counts, source=source)  # before a label is made for each strategy
        strategies = [[str(k + 1) for k in range(count)] for count in counts]
    p.take("}", "'}' closing the strategy list")
    comment = ""
    if (token := p.peek()) is not None and token.kind == "string":
        comment = token.text
        p.pos += 1
    shape = tuple(len(s) for s in strategies)
    check_game_size(shape, source=source)
    n = len(players)
    num_profiles = int(np.prod(shape))
    token = p.peek()
    if token is not None and token.kind == "{":
        p.pos += 1
        outcomes: list[list[float]] = []
        while (token := p.peek()) is not None and token.kind == "{":
            p.pos += 1
            p.take("string", "the quoted outcome name")
            values = []
            for player in players:
                p.skip_commas()
                values.append(p.number(f"the payoff of {player!r} in outcome {len(outcomes) + 1}"))
            p.skip_commas()
            p.take("}", f"'}}' closing outcome {len(outcomes) + 1} (one payoff per player, {n})")
            outcomes.append(values)
        p.take("}", "'}' closing the outcome list")
        table = np.zeros((len(outcomes) + 1, n))
        if outcomes:
            table[1:] = outcomes
        flat = np.empty((num_profiles, n))
        for k in range(num_profiles):
            token = p.take("number", f"the outcome index of profile {k + 1} of {num_profiles}")
            if not token.text.isdigit() or int(token.text) > len(outcomes):
                raise p.error(f"outcome index {token.text!r} is not between 0 and {len(outcomes)}", token)
            flat[k] = table[int(token.text)]
    else:
        values = []
        for k in range(num_profiles * n):
            values.append(p.number(f"payoff {k + 1} of {num_profiles * n} ({num_profiles} profiles x {n} players)"))
        flat = np.array(values).reshape(num_profiles, n)
    if (extra := p.peek()) is not None:
        raise p.error(f"unexpected {extra.text!r} after the last profile", extra)
    # Player 1 varies fastest: Fortran order over the strategy axes.
    payoffs = flat.reshape(shape[::-1] + (n,)).transpose(tuple(range(n - 1, -1, -1)) + (n,))
    game = MetaGame(costs_from_payoffs(payoffs), strategies, players, title)
    game.comment = comment
    return game


def read_nfg(path: str | Path) -> MetaGame:
    """Read a Gambit ``.nfg`` file (payoff or outcome version)."""
    path = Path(path)
    return loads_nfg(read_utf8(path), source=str(path))


def _quote(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _number(value: float) -> str:
    if value == 0 and np.signbit(value):
        return "-0"  # reads back as -0.0: the cost's sign of zero survives the round trip
    if value == int(value) and abs(value) < 1e15:
        return str(int(value))
    return repr(float(value))


def dumps_nfg(game: MetaGame, *, version: str = "outcome", comment: str = "") -> str:
    """The ``.nfg`` text of ``game`` (payoffs = -costs).

    Parameters
    ----------
    game : MetaGame
        A complete game.
    version : {"outcome", "payoff"}
        The outcome version keeps strategy labels (one outcome per profile, named by
        its labels); the payoff version writes strategy counts only, as Gambit does.
    comment : str
        Written as the file's comment line.

    Raises
    ------
    IncompleteGameError
        If the game has missing profiles: ``.nfg`` cannot hold them.
    """
    game.require_complete("writing a .nfg file")
    if version not in ("outcome", "payoff"):
        raise ValueError(f"version must be 'outcome' or 'payoff', not {version!r}")
    n = game.num_players
    payoffs = payoffs_from_costs(game.costs)
    # Player 1 fastest: Fortran order over the strategy axes.
    flat = payoffs.transpose(tuple(range(n - 1, -1, -1)) + (n,)).reshape(-1, n)
    lines = [f"NFG 1 R {_quote(game.title)} {{ " + " ".join(_quote(p) for p in game.players) + " }"]
    if version == "payoff":
        lines[0] += " { " + " ".join(str(s) for s in game.shape) + " }"
        lines.append(_quote(comment))
        lines.append("")
        lines.extend(" ".join(_number(v) for v in row) for row in flat)
    else:
        lines.append("")
        lines.append("{")
        lines.extend("{ " + " ".join(_quote(s) for s in labels) + " }" for labels in game.strategies)
        lines.append("}")
        lines.append(_quote(comment))
        lines.append("")
        lines.append("{")
        fortran = np.array(list(np.ndindex(*game.shape[::-1])))[:, ::-1]
        for profile, row in zip(fortran, flat, strict=True):
            name = " ".join(game.strategies[i][s] for i, s in enumerate(profile))
            lines.append("{ " + _quote(name) + " " + ", ".join(_number(v) for v in row) + " }")
        lines.append("}")
        lines.append(" ".join(str(k + 1) for k in range(len(flat))))
    return "\n".join(lines) + "\n"
