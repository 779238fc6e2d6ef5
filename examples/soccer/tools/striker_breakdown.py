#!/usr/bin/env python3
"""Who holds the striker role, from `tacit-sim match --trace DIR --trace-every 1` files.

Usage: python3 examples/soccer/tools/striker_breakdown.py DIR/tacit-*.jsonl

For each trace, over the traced ticks of play (state "playing", one tick = 1/30 s): the share in
which the field player truly nearest the ball (true poses, upright: status active or kicking)
holds the striker role; in which the role's holder is fallen (status fallen); in which no upright
robot holds it; and in which an upright striker other than the nearest stands within 0.5 m of
the nearest robot's distance to the ball (the hand-over's hysteresis). Standard library only.
"""
import json
import math
import sys

UPRIGHT = ("active", "kicking")


def breakdown(path):
    ticks = nearest_holds = holder_fallen = no_upright = close_other = 0
    with open(path) as f:
        for line in f:
            tick = json.loads(line)
            if tick["state"] != "playing":
                continue
            bx, by = tick["ball"]

            def dist(r):
                return math.hypot(r["pose"][0] - bx, r["pose"][1] - by)

            field = [r for r in tick["robots"] if r["n"] != 1 and r["status"] in UPRIGHT]
            if not field:
                continue
            ticks += 1
            nearest = min(field, key=dist)
            strikers = [r for r in tick["robots"] if r["role"] == "striker"]
            upright = [r for r in strikers if r["status"] in UPRIGHT]
            if any(r["status"] == "fallen" for r in strikers):
                holder_fallen += 1
            if nearest["role"] == "striker":
                nearest_holds += 1
            elif not upright:
                no_upright += 1
            elif dist(upright[0]) - dist(nearest) < 0.5:
                close_other += 1
    share = lambda n: n / ticks if ticks else 0.0
    print(f"{path}: nearest is striker {share(nearest_holds):.3f}, striker fallen "
          f"{share(holder_fallen):.3f}, no upright striker {share(no_upright):.3f}, "
          f"another striker within 0.5 m {share(close_other):.3f} ({ticks} ticks)")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit("usage: striker_breakdown.py TRACE.jsonl...")
    for p in sys.argv[1:]:
        breakdown(p)
