#!/usr/bin/env python3
"""Check the hand-designed paper maps (H1, H2, H3) against the paper's counts.

For each map prints: size, free cells, obstacle cells, row segments (the
paper's "cells": maximal runs of free cells within one row, Eq. 2), free cells
reachable from the start under 8-connectivity without corner cutting (a
diagonal step needs both orthogonal neighbours free), and the number of
4-connected components of free space.

Exits non-zero if any required count mismatches.

Usage: python3 maps/check_maps.py [MAP_DIR]   (default: directory of this script)
"""
import os
import sys
from collections import deque

# name: (height, width, free, obstacles, segments, start (row, col), all_reachable)
EXPECTED = {
    "h1.map": (5, 5, 21, 4, 7, (4, 0), True),
    "h2.map": (15, 15, 189, 36, 27, (14, 0), True),
    "h3.map": (50, 50, 2227, 273, 77, (0, 0), False),
}

# H3 pockets (free regions unreachable from the start) must stay small.
MAX_POCKET = 20


def parse(path):
    with open(path, "rb") as f:
        data = f.read()
    if b"\r" in data:
        raise ValueError("CR found; LF line endings required")
    lines = data.decode("ascii").split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    if len(lines) < 4 or lines[0] != "type octile":
        raise ValueError("bad header line 1: expected 'type octile'")
    h_key, h_val = lines[1].split()
    w_key, w_val = lines[2].split()
    if h_key != "height" or w_key != "width" or lines[3] != "map":
        raise ValueError("bad header")
    height, width = int(h_val), int(w_val)
    rows = lines[4:]
    if len(rows) != height:
        raise ValueError(f"expected {height} rows, found {len(rows)}")
    for r, row in enumerate(rows):
        if len(row) != width:
            raise ValueError(f"row {r}: expected width {width}, found {len(row)}")
        bad = set(row) - {".", "@"}
        if bad:
            raise ValueError(f"row {r}: unexpected characters {sorted(bad)}")
    return height, width, rows


def segments(rows):
    return sum(len([run for run in row.split("@") if run]) for row in rows)


def reachable_8_no_corner_cut(rows, start):
    h, w = len(rows), len(rows[0])
    free = lambda r, c: 0 <= r < h and 0 <= c < w and rows[r][c] == "."
    if not free(*start):
        return set()
    seen = {start}
    q = deque([start])
    while q:
        r, c = q.popleft()
        for dr in (-1, 0, 1):
            for dc in (-1, 0, 1):
                if dr == 0 and dc == 0:
                    continue
                nr, nc = r + dr, c + dc
                if not free(nr, nc) or (nr, nc) in seen:
                    continue
                if dr and dc and not (free(r + dr, c) and free(r, c + dc)):
                    continue  # no corner cutting
                seen.add((nr, nc))
                q.append((nr, nc))
    return seen


def components_4(rows):
    h, w = len(rows), len(rows[0])
    seen = set()
    comps = []
    for r0 in range(h):
        for c0 in range(w):
            if rows[r0][c0] != "." or (r0, c0) in seen:
                continue
            seen.add((r0, c0))
            q = deque([(r0, c0)])
            comp = set()
            while q:
                r, c = q.popleft()
                comp.add((r, c))
                for nr, nc in ((r - 1, c), (r + 1, c), (r, c - 1), (r, c + 1)):
                    if 0 <= nr < h and 0 <= nc < w and rows[nr][nc] == "." \
                            and (nr, nc) not in seen:
                        seen.add((nr, nc))
                        q.append((nr, nc))
            comps.append(comp)
    return comps


def check(path, expected):
    eh, ew, efree, eobs, eseg, start, all_reachable = expected
    errors = []
    h, w, rows = parse(path)
    free = sum(row.count(".") for row in rows)
    obs = sum(row.count("@") for row in rows)
    seg = segments(rows)
    reach = reachable_8_no_corner_cut(rows, start)
    comps = components_4(rows)
    unreachable = free - len(reach)

    print(f"{os.path.basename(path)}: size {h}x{w}, free {free}, obstacle {obs}, "
          f"segments {seg}, start {start}, reachable(8, no corner cut) {len(reach)}, "
          f"unreachable {unreachable}, components(4-conn) {len(comps)} sizes {sorted((len(k) for k in comps), reverse=True)}")

    if (h, w) != (eh, ew):
        errors.append(f"size {h}x{w} != {eh}x{ew}")
    if free != efree:
        errors.append(f"free {free} != {efree}")
    if obs != eobs:
        errors.append(f"obstacle {obs} != {eobs}")
    if seg != eseg:
        errors.append(f"segments {seg} != {eseg}")
    if rows[start[0]][start[1]] != ".":
        errors.append(f"start {start} is not free")
    if all_reachable:
        if unreachable != 0:
            errors.append(f"{unreachable} free cells unreachable from start")
        if len(comps) != 1:
            errors.append(f"{len(comps)} components, expected 1")
    else:
        # Everything outside the pockets is one 4-connected region containing
        # the start; pockets exist and are small.
        if unreachable == 0:
            errors.append("expected isolated pockets, found none")
        if reach not in comps:
            errors.append("start region is not a single 4-connected component")
        pockets = [len(k) for k in comps if k != reach]
        if sum(pockets) != unreachable:
            errors.append("unreachable cells do not match the non-start components")
        if pockets and max(pockets) > MAX_POCKET:
            errors.append(f"pocket of {max(pockets)} cells exceeds {MAX_POCKET}")
    for e in errors:
        print(f"  FAIL: {e}")
    return not errors


def main():
    map_dir = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
    ok = True
    for name, expected in EXPECTED.items():
        path = os.path.join(map_dir, name)
        try:
            ok &= check(path, expected)
        except (OSError, ValueError) as e:
            print(f"{name}: FAIL: {e}")
            ok = False
    print("OK" if ok else "FAILED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
