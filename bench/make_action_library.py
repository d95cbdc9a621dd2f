#!/usr/bin/env python3
"""Writes a large action library for timing the loader (bench_library_load.cc makes the
same text in memory; this is for timing the program, e.g. with /usr/bin/time -v).

  bench/make_action_library.py [--actions N] [--style flow|block] OUT.yaml

N primitive actions p0 .. p<N-1> (default 100,000: 3.6 MB in flow style), then one
composite action `all` whose steps call p0, the last one and p5000 (so that the
whole-library reference checks have something to resolve). Flow style writes one
mapping per line, `  - {name: p7, primitive: true}`; block style two lines,
`  - name: p7` / `    primitive: true`.
"""
import argparse
import sys


def library(actions: int, style: str) -> str:
    lines = ["robot: {name: R}", "actions:"]
    for i in range(actions):
        if style == "flow":
            lines.append(f"  - {{name: p{i}, primitive: true}}")
        else:
            lines.append(f"  - name: p{i}")
            lines.append("    primitive: true")
    last = actions - 1
    middle = min(5000, last)
    lines.append(f"  - {{name: all, steps: [p0, p{last}, p{middle}]}}")
    return "\n".join(lines) + "\n"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--actions", type=int, default=100_000)
    parser.add_argument("--style", choices=("flow", "block"), default="flow")
    parser.add_argument("out")
    args = parser.parse_args()
    if args.actions < 1:
        parser.error("--actions must be at least 1")
    with open(args.out, "w", encoding="utf-8") as out:
        out.write(library(args.actions, args.style))
    return 0


if __name__ == "__main__":
    sys.exit(main())
