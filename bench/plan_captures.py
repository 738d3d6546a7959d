#!/usr/bin/env python3
"""Derive a plan from a plan.json for evaluation experiments (docs/RESULTS.md), then run
`plan3d eval --plan OUT`. The path is kept; only which viewpoints are captured changes.

  bench/plan_captures.py first N IN OUT          keep the viewpoints up to the N-th capture
  bench/plan_captures.py demote R DEG IN OUT     a capture within R m and DEG deg (yaw and pitch)
                                                 of an earlier kept capture becomes a matching
                                                 (fly-through) view
"""
import json
import os
import math
import sys


def first(n, plan):
    kept, captures = [], 0
    for v in plan["viewpoints"]:
        if v["type"] == "capture":
            if captures == n:
                break
            captures += 1
        kept.append(v)
    plan["viewpoints"] = kept
    plan["segments"] = plan["segments"][: max(0, len(kept) - 1)]
    return f"{captures} captures, {len(kept)} viewpoints"


def demote(radius_m, deg, plan):
    def near(a, b):
        yaw = abs((a["yaw_deg"] - b["yaw_deg"] + 180) % 360 - 180)
        return math.dist(a["position"], b["position"]) <= radius_m and yaw <= deg and abs(a["pitch_deg"] - b["pitch_deg"]) <= deg

    kept, demoted = [], 0
    for v in plan["viewpoints"]:
        if v["type"] != "capture":
            continue
        if any(near(v, k) for k in kept):
            v["type"] = "matching"
            demoted += 1
        else:
            kept.append(v)
    return f"{len(kept)} captures kept, {demoted} demoted"


def main(argv):
    try:
        if len(argv) == 5 and argv[1] == "first":
            n, src, dst = int(argv[2]), argv[3], argv[4]
            if n < 1:
                raise ValueError(f"N = {n}: must be at least 1")
            action = lambda p: first(n, p)
        elif len(argv) == 6 and argv[1] == "demote":
            r, deg, src, dst = float(argv[2]), float(argv[3]), argv[4], argv[5]
            if not (r >= 0 and deg >= 0):
                raise ValueError(f"R = {argv[2]}, DEG = {argv[3]}: must not be negative")
            action = lambda p: demote(r, deg, p)
        else:
            sys.exit(__doc__)
        with open(src) as f:
            plan = json.load(f)
        what = action(plan)
    except (ValueError, OSError, KeyError, json.JSONDecodeError) as e:
        sys.exit(f"error: {e}")
    tmp = dst + ".tmp"
    with open(tmp, "w") as f:
        json.dump(plan, f)
    os.replace(tmp, dst)  # nothing half-written
    print(f"{dst}: {what}")


if __name__ == "__main__":
    main(sys.argv)
