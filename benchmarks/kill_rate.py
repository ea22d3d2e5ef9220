"""The checker's kill rate on the bug catalogue: `python benchmarks/kill_rate.py`.

Prints the markdown table that docs/testing.md records: the default search budget (100
examples per property, seed 0) and no sweep, so that the table measures the search
alone (the sweep only adds catches); `--sweep N` adds a sweep of N joint vectors.
"""

from __future__ import annotations

import argparse

from er_dvlp.testing.mutants import kill_rate

if __name__ == "__main__":
    ap = argparse.ArgumentParser(description="kill rate of the bug catalogue")
    ap.add_argument("--sweep", type=int, default=0, help="sweep size (default 0: none)")
    ap.add_argument("--examples", type=int, default=100, help="search examples per property")
    args = ap.parse_args()
    rows = kill_rate(examples=args.examples, sweep=args.sweep)
    print("| bug | caught | by property | on robot |\n|---|---|---|---|")
    for r in rows:
        robot = str(r["robot"]).rsplit("/", 1)[-1] if r["robot"] else "-"
        print(f"| {r['mutant']} | {'yes' if r['killed'] else 'NO'} | {r['property'] or '-'} "
              f"| {robot} |")
    killed = sum(1 for r in rows if r["killed"])
    print(f"\nkill rate: {killed}/{len(rows)} = {100 * killed / len(rows):.0f} %")
