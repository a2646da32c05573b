#!/usr/bin/env python3
"""Checks each workspace crate's declared rust-version against its dependency tree.

For every member of the workspace: the largest `rust-version` among the crates its normal
(non-dev, non-build) dependencies pull in, transitively, for the host platform, must not exceed
the member's own declared `rust-version`. Prints one line per member and exits 1 on a crate that
declares less than its tree needs. (That the declared version really builds is checked by
`cargo +VERSION check`, which .ci/run runs for the library crates.)

Usage: python3 tools/msrv.py   (in the workspace; reads `cargo metadata`)
"""
import json
import subprocess
import sys


def version(v):
    """`1.88` and `1.88.0` alike: three numbers."""
    parts = [int(x) for x in v.split(".")] if v else [0]
    return tuple((parts + [0, 0])[:3])


def main():
    meta = json.loads(
        subprocess.check_output(
            ["cargo", "metadata", "--format-version", "1", "--locked", "--filter-platform",
             subprocess.check_output(["rustc", "-vV"], text=True).split("host: ")[1].split()[0]]
        )
    )
    packages = {p["id"]: p for p in meta["packages"]}
    nodes = {n["id"]: n for n in meta["resolve"]["nodes"]}
    bad = 0
    for member in meta["workspace_members"]:
        seen, stack, need = set(), [member], ((0,), "")
        while stack:
            pid = stack.pop()
            for dep in nodes[pid]["deps"]:
                normal = any(k["kind"] is None for k in dep["dep_kinds"])
                if not normal or dep["pkg"] in seen:
                    continue
                seen.add(dep["pkg"])
                stack.append(dep["pkg"])
                p = packages[dep["pkg"]]
                v = version(p.get("rust_version"))
                if v > need[0]:
                    need = (v, f'{p["name"]} {p["version"]}')
        pkg = packages[member]
        declared = version(pkg.get("rust_version"))
        ok = declared >= need[0]
        bad += not ok
        needs = ".".join(map(str, need[0]))
        print(f'{pkg["name"]}: declares {pkg.get("rust_version")}, its tree needs {needs} '
              f'({need[1] or "nothing"}) {"ok" if ok else "TOO LOW"}')
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
