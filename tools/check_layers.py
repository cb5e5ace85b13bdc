#!/usr/bin/env python3
"""Checks that every #include "..." of the project's own code points down the layers.

Each folder is one layer (docs/DESIGN.md draws them); a file may include its own folder and
any folder of a lower rank, never one of the same rank or above. Exit 1, naming every upward
include, when one is found; 0 otherwise. Run by .ci/run and by ctest (layers.includes_point_down).
"""
import pathlib
import re
import sys

# Bottom to top. Folders of one rank are siblings: neither may include the other.
RANKS = [
    ["src/core"],                             # value types, geometry, joint-list text
    ["src/platform"],                         # files, signals, sockets, SHA-256
    ["src/model"],                            # the compiled scene, its arm, TCP and pair set
    ["src/kinematics", "src/collision"],      # forward/inverse kinematics; the checker
    ["src/certify"],                          # certified segments, edges, blends, boxes
    ["planners"],                             # planners, smoothing, the registry
    ["src/io", "src/edit"],                   # file formats and the robot link; MJCF editing
    ["src/render"],                           # EGL playback
    ["src/app"],                              # the application layer the front ends share
    ["cli", "python", "tests"],               # front ends and tests
]
RANK = {folder: i for i, folders in enumerate(RANKS) for folder in folders}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)


def folder_of(path):
    parts = pathlib.PurePosixPath(path).parts
    for n in (2, 1):
        key = "/".join(parts[:n])
        if key in RANK:
            return key
    return None


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".")
    bad, checked = [], 0
    # Only the ranked folders: build trees and the rest are no layer.
    paths = sorted(p for folder in RANK for p in (root / folder).glob("**/*")
                   if p.suffix in (".h", ".cc"))
    for path in paths:
        rel = path.relative_to(root).as_posix()
        here = folder_of(rel)
        for include in INCLUDE.findall(path.read_text(encoding="utf-8", errors="replace")):
            there = folder_of(include)
            if there is None or there == here:
                continue
            checked += 1
            if RANK[there] >= RANK[here]:
                bad.append(f"{rel}: includes {include} ({there}, rank {RANK[there]}) from "
                           f"{here} (rank {RANK[here]})")
    for line in bad:
        print(line)
    print(f"check_layers: {checked} includes across folders, {len(bad)} upward", file=sys.stderr)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
