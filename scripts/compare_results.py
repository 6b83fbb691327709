#!/usr/bin/env python3
"""Compares two results folders (two `mast suite --out` trees, or two runs) number by number:
every CSV cell and every number under "outputs" in summary.json, sweep.json and the like.
Timings, provenance and file lists are left out; text cells must be equal; fields that only the
new tree has are listed once as added.

    /usr/bin/python3 scripts/compare_results.py OLD NEW [--rtol 1e-9] [--atol 1e-12]

Prints one line per file that differs (the first difference and where) and exits 1 if any
does, 0 when every number agrees within the tolerances. A numeric column that became text (a
category written by its name) agrees when its codes map one to one onto the names; it is
listed with the mapping."""
import csv
import json
import math
import os
import sys

SKIP_KEYS = {"provenance", "timings_s", "files", "started_utc", "wall_time_s", "seconds", "config_file",
             "out", "figures_error"}


ADDED = set()


def close(a, b, rtol, atol):
    if a == b:
        return True
    if isinstance(a, float) and isinstance(b, float):
        if math.isnan(a) or math.isnan(b):
            return math.isnan(a) and math.isnan(b)
        return abs(a - b) <= atol + rtol * max(abs(a), abs(b))
    return a == b


def cell(v):
    try:
        return float(v)
    except ValueError:
        return v


def compare_csv(a, b, rtol, atol, notes):
    with open(a, newline="") as f:
        ra = list(csv.reader(f))
    with open(b, newline="") as f:
        rb = list(csv.reader(f))
    if not ra or not rb or ra[0] != rb[0]:
        return f"header differs: {ra[0] if ra else []} vs {rb[0] if rb else []}"
    if len(ra) != len(rb):
        return f"{len(ra) - 1} rows vs {len(rb) - 1}"
    # A column whose numbers became text (a category written by name) is compared apart: it is
    # reported as recoded when its old codes map one to one onto the new names.
    recoded = []
    for c, name in enumerate(ra[0]):
        old_num = all(isinstance(cell(r[c]), float) for r in ra[1:])
        new_txt = any(not isinstance(cell(r[c]), float) for r in rb[1:])
        if old_num and new_txt:
            pairs = {(x[c], y[c]) for x, y in zip(ra[1:], rb[1:])}
            one_to_one = len({p[0] for p in pairs}) == len(pairs) == len({p[1] for p in pairs})
            if not one_to_one:
                return f"column '{name}' recoded as text, but not one to one: {sorted(pairs)[:4]}"
            recoded.append(f"{name}: " + ", ".join(f"{u}->{v}" for u, v in sorted(pairs)))
    for i, (x, y) in enumerate(zip(ra[1:], rb[1:]), 2):
        for c, (u, v) in enumerate(zip(x, y)):
            if any(r.startswith(ra[0][c] + ":") for r in recoded):
                continue
            if not close(cell(u), cell(v), rtol, atol):
                return f"line {i}, column '{ra[0][c]}': {u} vs {v}"
    notes.extend(recoded)
    return None


def walk_json(a, b, path, rtol, atol, out):
    """Appends every difference under path to out."""
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if k in SKIP_KEYS:
                continue
            if k not in a:  # a field the new revision adds: listed once, not a difference
                ADDED.add(f"{path}.{k}")
                continue
            if k not in b:
                out.append(f"{path}.{k}: only in old")
                continue
            walk_json(a[k], b[k], f"{path}.{k}", rtol, atol, out)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            out.append(f"{path}: {len(a)} items vs {len(b)}")
            return
        for i, (x, y) in enumerate(zip(a, b)):
            walk_json(x, y, f"{path}[{i}]", rtol, atol, out)
    elif isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        if not close(float(a), float(b), rtol, atol):
            out.append(f"{path}: {a} vs {b}")
    elif a != b:
        out.append(f"{path}: {json.dumps(a)[:80]} vs {json.dumps(b)[:80]}")


def main(argv):
    args = [a for a in argv[1:] if not a.startswith("--")]
    opts = dict(zip(argv[1::1], argv[2::1]))
    rtol = float(opts.get("--rtol", 1e-9))
    atol = float(opts.get("--atol", 1e-12))
    if len(args) < 2:
        print(__doc__)
        return 2
    old, new = args[0], args[1]
    differ = same = 0
    for dirpath, _, files in os.walk(old):
        for name in sorted(files):
            a = os.path.join(dirpath, name)
            rel = os.path.relpath(a, old)
            b = os.path.join(new, rel)
            if not (name.endswith(".csv") or name.endswith(".json")):
                continue
            if not os.path.exists(b):
                print(f"{rel}: missing in {new}")
                differ += 1
                continue
            notes = []
            if name.endswith(".csv"):
                d = compare_csv(a, b, rtol, atol, notes)
            else:
                with open(a) as f:
                    ja = json.load(f)
                with open(b) as f:
                    jb = json.load(f)
                found = []
                walk_json(ja, jb, name, rtol, atol, found)
                d = "; ".join(found[:5]) + (f" (and {len(found) - 5} more)" if len(found) > 5 else "") if found else None
            if d:
                print(f"{rel}: {d}")
                differ += 1
            else:
                same += 1
                for n in notes:
                    print(f"{rel}: every number agrees; column {n} (now text)")
    for field in sorted(ADDED):
        print(f"added in new: {field}")
    print(f"{same} files agree within rtol {rtol:g}, atol {atol:g}; {differ} differ")
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
