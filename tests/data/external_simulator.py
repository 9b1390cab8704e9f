"""A tiny external simulator speaking egtakit's JSON-lines protocol (used by the tests).

Costs are a deterministic function of the schedule: player i pays, per segment, its
role index + 1 times the segment number, plus the state's first number.

Options (for fault tests): --sleep S (per profile), --log FILE (append one line per
evaluated profile), --fail LABEL, --hang LABEL, --nan LABEL, --crash LABEL, where LABEL
is the schedule written like "leader>follower|follower>follower" (players split by |),
--flaky FILE (fail the first time a profile is seen, recorded in FILE).

Hostile options: --partial LABEL (write half an answer line, then stall), --stray LABEL (write
an unasked-for line before the answer), --duplicate LABEL (answer twice), --bool LABEL (costs
``[true, "7.5"]``), --sleeper FILE (start a grandchild ``sleep 300`` and write its pid to FILE),
--once FILE (--stray and --duplicate strike once per label, across restarts, recorded in FILE), --banner
(a library's warning on stdout before the first answer after every start), --garbage (only non-JSON lines).
"""

import argparse
import json
import sys
import time

parser = argparse.ArgumentParser()
parser.add_argument("--sleep", type=float, default=0.0)
parser.add_argument("--log")
parser.add_argument("--fail", action="append", default=[])
parser.add_argument("--hang", action="append", default=[])
parser.add_argument("--nan", action="append", default=[])
parser.add_argument("--crash", action="append", default=[])
parser.add_argument("--flaky")
parser.add_argument("--partial", action="append", default=[])
parser.add_argument("--stray", action="append", default=[])
parser.add_argument("--duplicate", action="append", default=[])
parser.add_argument("--bool", action="append", default=[])
parser.add_argument("--sleeper")
parser.add_argument("--once")
parser.add_argument("--banner", action="store_true")
parser.add_argument("--garbage", action="store_true")
args = parser.parse_args()


def strikes(label):
    """Whether a one-off fault strikes this label now (always, without --once)."""
    if not args.once:
        return True
    try:
        struck = open(args.once).read().split("\n")
    except FileNotFoundError:
        struck = []
    if label in struck:
        return False
    with open(args.once, "a") as handle:
        handle.write(label + "\n")
    return True


if args.sleeper:
    import subprocess

    sleeper = subprocess.Popen(["sleep", "300"])
    with open(args.sleeper, "w") as handle:
        handle.write(str(sleeper.pid))

first = True
for line in sys.stdin:
    request = json.loads(line)
    if args.banner and first:
        print("UserWarning: numpy.core is deprecated; this program says so on stdout", flush=True)
    first = False
    if args.garbage:
        while True:
            print("progress: 12 %", flush=True)
            time.sleep(0.01)
    schedule = request["schedule"]
    players = len(schedule[0])
    label = "|".join(">".join(segment[i] for segment in schedule) for i in range(players))
    if args.sleep:
        time.sleep(args.sleep)
    if label in args.crash:
        sys.exit(3)
    if label in args.hang:
        time.sleep(3600)
    if label in args.partial:
        sys.stdout.write('{"id": ' + str(request["id"]) + ', "costs": [1')
        sys.stdout.flush()
        time.sleep(3600)
    if label in args.stray and strikes(label):
        print("debug: a line nobody asked for", flush=True)
    if label in args.bool:
        print(json.dumps({"id": request["id"], "costs": [True, "7.5"]}), flush=True)
        continue
    if args.flaky:
        try:
            seen = open(args.flaky).read().split("\n")
        except FileNotFoundError:
            seen = []
        if label not in seen:
            with open(args.flaky, "a") as handle:
                handle.write(label + "\n")
            print(json.dumps({"id": request["id"], "error": "flaky first attempt"}), flush=True)
            continue
    if label in args.fail:
        print(json.dumps({"id": request["id"], "error": "asked to fail"}), flush=True)
        continue
    costs = [
        request["state"][0] + sum((r[i] + 1) * (d + 1) for d, r in enumerate(request["roles"])) for i in range(players)
    ]
    if label in args.nan:
        costs[0] = float("nan")
    if args.log:
        with open(args.log, "a") as handle:
            handle.write(label + "\n")
    print(json.dumps({"id": request["id"], "costs": costs}), flush=True)
    if label in args.duplicate and strikes(label):
        print(json.dumps({"id": request["id"], "costs": costs}), flush=True)
