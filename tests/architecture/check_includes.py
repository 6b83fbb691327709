#!/usr/bin/env python3
"""The include directions of the tree, checked.

Floors (top-level folders), each using only those below it:
    common  <  dynamics, solvers  <  problems  <  fitting  <  experiments
dynamics and solvers do not use each other, and only the harness of experiments/ reads TOML
(config/ and sweep/: nothing below experiments reads a config file).

Rooms inside experiments/, each using only its own and those below it:
    harness  config/ results/ runner/ sweep/
    kinds    one folder per thesis chapter, in thesis order; a kind may use the harness and the
             kinds of earlier chapters (protocol co-simulates chapter 6's consensus, traffic reuses
             its dwell-time families, traffic_fit the traffic configs), never a later one
    front    registry/ (the shipped kinds), then cli/ (the program) and python/ (the module),
             which do not use each other

Usage: check_includes.py ROOT      (exit 1 and one line per violation)
       check_includes.py --self-test
"""
import os
import re
import sys
import tempfile

FLOORS = {"common": 0, "dynamics": 1, "solvers": 1, "problems": 2, "fitting": 3, "experiments": 4}
HARNESS = ["config", "results", "runner", "sweep"]
KINDS = ["time_optimal", "quadrotor", "consensus_tracking", "consensus", "protocol", "traffic", "traffic_fit"]
FRONT = {"registry": 0, "cli": 1, "python": 1}
INCLUDE = re.compile(r'^\s*#\s*include\s*"mast/([A-Za-z_]+)/(?:([A-Za-z_]+)/)?')
TOML = re.compile(r'^\s*#\s*include\s*<toml\+\+/')


def room_rank(folder):
    """(room, order) of a folder of experiments/, or None for an unknown folder."""
    if folder in HARNESS:
        return (0, 0)
    if folder in KINDS:
        return (1, KINDS.index(folder))
    if folder in FRONT:
        return (2, FRONT[folder])
    return None


def violations(root):
    out = []
    for floor in FLOORS:
        base = os.path.join(root, floor)
        for dirpath, _, files in os.walk(base):
            for name in sorted(files):
                if not name.endswith((".hpp", ".cpp")):
                    continue
                path = os.path.join(dirpath, name)
                rel = os.path.relpath(path, root)
                parts = rel.split(os.sep)
                room = parts[1] if floor == "experiments" and len(parts) > 2 else None
                with open(path, encoding="utf-8") as f:
                    for number, line in enumerate(f, 1):
                        where = f"{rel}:{number}: "
                        if TOML.match(line) and not (floor == "experiments" and room in HARNESS):
                            out.append(where + "reads TOML outside the harness of experiments/")
                        m = INCLUDE.match(line)
                        if not m:
                            continue
                        target, sub = m.group(1), m.group(2)
                        if target == "version.hpp" or target not in FLOORS:
                            continue
                        if target != floor and FLOORS[target] >= FLOORS[floor]:
                            out.append(where + f"{floor}/ includes {target}/, which is not below it")
                            continue
                        if floor != "experiments" or target != "experiments" or room is None or sub is None:
                            continue
                        mine, theirs = room_rank(room), room_rank(sub)
                        if mine is None:
                            out.append(where + f"experiments/{room}/ is in no room (add it to tests/architecture/check_includes.py)")
                            break
                        if theirs is None:
                            out.append(where + f"includes experiments/{sub}/, which is in no room")
                            continue
                        if sub == room:
                            continue
                        if theirs[0] > mine[0]:
                            out.append(where + f"experiments/{room}/ includes experiments/{sub}/, a room above its own")
                        elif theirs[0] == mine[0] and mine[0] == 1 and theirs[1] > mine[1]:
                            out.append(where + f"chapter {room}/ includes the later chapter {sub}/")
                        elif theirs[0] == mine[0] and mine[0] == 2 and theirs[1] >= mine[1]:
                            out.append(where + f"experiments/{room}/ includes experiments/{sub}/ of the same front room")
    return out


def self_test():
    """Writes a small tree with one violation of each rule and checks each is found."""
    bad = {
        "dynamics/a.hpp": '#include "mast/solvers/nlp/problem.hpp"\n',
        "common/b.cpp": '#include "mast/dynamics/double_integrator.hpp"\n',
        "problems/c.cpp": "#include <toml++/toml.h>\n",
        "experiments/runner/d.cpp": '#include "mast/experiments/traffic/traffic_config.hpp"\n',
        "experiments/consensus/e.cpp": '#include "mast/experiments/protocol/protocol_config.hpp"\n',
        "experiments/traffic/f.cpp": '#include "mast/experiments/cli/exit_status.hpp"\n',
        "experiments/python/g.cpp": '#include "mast/experiments/cli/run_command.hpp"\n',
    }
    good = {
        "fitting/h.cpp": '#include "mast/problems/x.hpp"\n#include "mast/common/text.hpp"\n',
        "experiments/protocol/i.cpp": '#include "mast/experiments/consensus/network_config.hpp"\n'
                                      '#include "mast/experiments/runner/experiment.hpp"\n',
        "experiments/cli/j.cpp": '#include "mast/experiments/registry/shipped_kinds.hpp"\n',
        "experiments/config/k.cpp": "#include <toml++/toml.h>\n",
    }
    with tempfile.TemporaryDirectory() as root:
        for rel, text in {**bad, **good}.items():
            os.makedirs(os.path.join(root, os.path.dirname(rel)), exist_ok=True)
            with open(os.path.join(root, rel), "w", encoding="utf-8") as f:
                f.write(text)
        found = violations(root)
        flagged = {v.split(":", 1)[0] for v in found}
        expected = set(bad)
        if flagged != expected:
            print("self-test failed: flagged", sorted(flagged), "expected", sorted(expected))
            return 1
    print(f"self-test: {len(bad)} planted violations found, {len(good)} allowed includes passed")
    return 0


def main(argv):
    if argv[1:] == ["--self-test"]:
        return self_test()
    if len(argv) != 2:
        print(__doc__)
        return 2
    found = violations(argv[1])
    for v in found:
        print(v)
    if found:
        return 1
    print("include directions: every floor and every room of experiments/ uses only those below it")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
