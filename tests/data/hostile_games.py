"""A corpus of hostile game files, generated (not committed): malformed, extreme, oversized.

``cases(folder)`` writes each case into ``folder`` and returns ``(name, path, expected)``
triples, where ``expected`` is ``"refused"`` (exit 2 with one line naming the file) or
``"read"`` (a valid, if odd, game that must load). Run as a script to write them to a folder.
"""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path

HEADER = "strategy:A,strategy:B,cost:A,cost:B\n"


def _csv(rows: list[str]) -> str:
    return HEADER + "".join(row + "\n" for row in rows)


def cases(folder: Path) -> list[tuple[str, Path, str]]:
    """Write every case into ``folder``; return (name, path, expected)."""
    folder.mkdir(parents=True, exist_ok=True)
    out: list[tuple[str, Path, str]] = []

    def add(name: str, content: str | bytes, expected: str = "refused") -> None:
        path = folder / name
        path.write_bytes(content if isinstance(content, bytes) else content.encode("utf-8"))
        out.append((name, path, expected))

    full = ["x,x,1,2", "x,y,3,4", "y,x,5,6", "y,y,7,8"]
    for suffix in (".csv", ".nfg", ".json"):
        add(f"empty{suffix}", "")
        add(f"blank{suffix}", "   \n\n\t\n")
        add(f"binary{suffix}", bytes(range(256)) * 4)
        add(f"latin1{suffix}", "caf\xe9,\xe9t\xe9\n".encode("latin-1"))
        add(f"bom-only{suffix}", "\ufeff")
    # CSV
    add("header-only.csv", HEADER)
    add("unknown-column.csv", "strategy:A,cost:A,extra\nx,1,2\n")
    add("duplicate-profile.csv", _csv(full + ["x,x,9,9"]), "read")  # a repeated row is a sample
    add("nan-cost.csv", _csv(["x,x,nan,2", *full[1:]]))
    add("inf-cost.csv", _csv(["x,x,inf,2", *full[1:]]))
    add("text-cost.csv", _csv(["x,x,abc,2", *full[1:]]))
    add("half-empty-costs.csv", _csv(["x,x,,2", *full[1:]]))
    add("missing-profile.csv", _csv(full[:3]))
    add("too-many-fields.csv", _csv(["x,x,1,2,3", *full[1:]]))
    add("empty-label.csv", _csv([",x,1,2", *full[1:]]))
    add("unterminated-quote.csv", _csv(['"x,x,1,2', *full[1:]]))
    add("huge-exponent.csv", _csv(["x,x,1e30000000,2", *full[1:]]))
    # a few kilobytes whose distinct labels declare ~10^13 profiles
    rows = [f"a{i},b{i},1,1" for i in range(120)]
    add(
        "size-bomb.csv",
        "strategy:A,strategy:B,strategy:C,cost:A,cost:B,cost:C\n"
        + "".join(f"a{i},b{i},c{i},1,1,1\n" for i in range(60_000 // 60)),
    )
    add("missing-costs-round-trip.csv", _csv(["x,x,1,2", "x,y,,", "y,x,5,6", "y,y,7,8"]), "read")
    add("carriage-return-label.csv", '"strategy:A","strategy:B","cost:A","cost:B"\n"x\ry","u","1","2"\n', "read")
    del rows
    # NFG
    add("strategy-bomb.nfg", 'NFG 1 R "x" { "a" "b" } { 100000000000 1 }\n')
    add("profile-bomb.nfg", 'NFG 1 R "x" { "a" "b" "c" } { 100000 100000 100000 }\n')
    add("exponent-bomb.nfg", 'NFG 1 R "x" { "a" "b" } { 1 1 }\n""\n1e30000000/1 1\n')
    add("zero-denominator.nfg", 'NFG 1 R "x" { "a" "b" } { 1 1 }\n""\n1/0 1\n')
    add("unterminated-string.nfg", 'NFG 1 R "x { "a" "b" } { 1 1 }\n')
    add("no-braces.nfg", 'NFG 1 R "x" "a" "b" 1 1\n')
    add("negative-count.nfg", 'NFG 1 R "x" { "a" "b" } { -2 1 }\n""\n1 2\n')
    add("too-few-payoffs.nfg", 'NFG 1 R "x" { "a" "b" } { 2 2 }\n""\n1 2 3\n')
    add("not-nfg.nfg", "hello world\n")
    add("many-players.nfg", 'NFG 1 R "x" { ' + " ".join(f'"p{i}"' for i in range(70)) + " } { " + "1 " * 70 + "}\n")
    add(
        "26-players.nfg",
        'NFG 1 R "x" { '
        + " ".join(f'"p{i}"' for i in range(26))
        + " } { "
        + "1 " * 26
        + '}\n""\n'
        + " ".join("0" for _ in range(26))
        + "\n",
        "read",
    )
    # JSON
    add("deep.json", "[" * 5000 + "]" * 5000)
    add(
        "deep-costs.json",
        json.dumps(
            {"format": "egtakit-metagame", "version": 1, "players": ["a"], "strategies": [["x"]], "costs": None}
        ).replace("null", "[" * 3000 + "]" * 3000),
    )
    add("wrong-format.json", json.dumps({"format": "something-else"}))
    add("not-an-object.json", "[1, 2, 3]")
    add(
        "ragged-costs.json",
        json.dumps(
            {
                "format": "egtakit-metagame",
                "version": 1,
                "players": ["A", "B"],
                "strategies": [["x", "y"], ["u"]],
                "costs": [[[1, 2]], [[3]]],
            }
        ),
    )
    add(
        "bool-costs.json",
        json.dumps(
            {"format": "egtakit-metagame", "version": 1, "players": ["A"], "strategies": [["x"]], "costs": [[True]]}
        ),
    )
    add(
        "string-costs.json",
        json.dumps(
            {"format": "egtakit-metagame", "version": 1, "players": ["A"], "strategies": [["x"]], "costs": [["7.5"]]}
        ),
    )
    add(
        "shape-mismatch.json",
        json.dumps(
            {
                "format": "egtakit-metagame",
                "version": 1,
                "players": ["A", "B"],
                "strategies": [["x"], ["u"]],
                "costs": [[[1, 2, 3]]],
            }
        ),
    )
    add(
        "strategy-bomb.json",
        json.dumps(
            {
                "format": "egtakit-metagame",
                "version": 1,
                "players": ["A", "B"],
                "strategies": [[str(i) for i in range(100000)]] * 2,
                "costs": [],
            }
        ),
    )
    add(
        "one-player.json",
        json.dumps(
            {
                "format": "egtakit-metagame",
                "version": 1,
                "players": ["solo"],
                "strategies": [["x", "y"]],
                "costs": [[2.0], [1.0]],
            }
        ),
        "read",
    )
    add(
        "huge-number.json",
        '{"format": "egtakit-metagame", "version": 1, "players": ["A"], "strategies": [["x"]], "costs": [[1e400]]}',
    )
    # not files
    (folder / "a-folder.json").mkdir(exist_ok=True)
    out.append(("a-folder.json", folder / "a-folder.json", "refused"))
    loop = folder / "loop.csv"
    if not loop.is_symlink():
        os.symlink(loop, loop)
    out.append(("loop.csv", loop, "refused"))
    return out


if __name__ == "__main__":
    for name, _, expected in cases(Path(sys.argv[1] if len(sys.argv) > 1 else "hostile")):
        print(f"{expected:8} {name}")
