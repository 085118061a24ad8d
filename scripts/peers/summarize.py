#!/usr/bin/env python3
"""The table of docs/RESULTS.md, "pymoo's NSGA-II": per scenario, the median
hypervolume of the pymoo runs in DIR (pymoo_nsga2.py's files,
<scenario>.seed<K>.json) beside `nmopso`'s and `nmopso-paper`'s on the same
seeds, and the two-sided rank-sum p-value of each against pymoo's.

    python3 scripts/peers/summarize.py docs/results/pymoo [--binary target/release/nmopso]

Only seeds with a file for every scenario are used. The two NMOPSOs are
planned here (`nmopso plan SCENARIO --algorithm A --seed K`, the paper
budget, about 0.1 s a run) and their hypervolume read from the front file
(`metrics.hypervolume`, reference (1, 1, 1, 1)). The rank-sum is the one of
src/compare/ranksum.rs (midranks, normal approximation with tie and
continuity corrections), written out again below; standard library only.
"""

import argparse
import glob
import json
import math
import os
import re
import statistics
import subprocess
import sys
import tempfile

SCENARIOS = ["christmas-1", "christmas-2", "christmas-3", "christmas-4"]


def rank_sum_p(x, y):
    """Two-sided p of the Wilcoxon rank-sum test, as src/compare/ranksum.rs."""
    nx, ny = len(x), len(y)
    pooled = sorted([(v, True) for v in x] + [(v, False) for v in y], key=lambda p: p[0])
    n = len(pooled)
    rank_sum = tie_term = 0.0
    i = 0
    while i < n:
        j = i
        while j + 1 < n and pooled[j + 1][0] == pooled[i][0]:
            j += 1
        midrank = (i + j + 2) / 2
        t = j - i + 1
        tie_term += t ** 3 - t
        rank_sum += midrank * sum(1 for p in pooled[i:j + 1] if p[1])
        i = j + 1
    u = rank_sum - nx * (nx + 1) / 2
    total = nx + ny
    variance = nx * ny / 12 * ((total + 1) - tie_term / (total * (total - 1))) if total > 1 else 0
    if not x or not y or variance <= 0:
        return 1.0
    d = u - nx * ny / 2
    z = math.copysign(max(abs(d) - 0.5, 0.0), d) / math.sqrt(variance)
    return min(1.0, math.erfc(abs(z) / math.sqrt(2)))


def nmopso_hv(binary, algorithm, scenario, seed, tmp):
    out = os.path.join(tmp, f"{algorithm}.{scenario}.{seed}.json")
    r = subprocess.run([binary, "plan", scenario, "--algorithm", algorithm, "--seed", str(seed),
                        "--quiet", "--out", out], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"nmopso plan failed: {r.stderr.strip()}")
    with open(out) as f:
        return json.load(f)["metrics"]["hypervolume"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("--binary", default="target/release/nmopso")
    a = ap.parse_args()
    runs = {}
    for path in glob.glob(os.path.join(a.dir, "*.seed*.json")):
        m = re.fullmatch(r"(.+)\.seed(\d+)\.json", os.path.basename(path))
        with open(path) as f:
            runs[(m.group(1), int(m.group(2)))] = json.load(f)["hypervolume"]
    seeds = sorted(k for k in {s for _, s in runs} if all((sc, k) in runs for sc in SCENARIOS))
    if not seeds:
        sys.exit(f"{a.dir}: no seed has a run on every scenario")
    print(f"seeds {seeds[0]}..{seeds[-1]}" if seeds == list(range(seeds[0], seeds[-1] + 1))
          else f"seeds {seeds}", f"({len(seeds)})")
    print("| scenario | pymoo NSGA-II | `nmopso` | `nmopso-paper` |")
    print("| --- | --- | --- | --- |")
    with tempfile.TemporaryDirectory() as tmp:
        for sc in SCENARIOS:
            peer = [runs[(sc, k)] for k in seeds]
            cells = [f"{statistics.median(peer):.3f}"]
            for alg in ["nmopso", "nmopso-paper"]:
                ours = [nmopso_hv(a.binary, alg, sc, k, tmp) for k in seeds]
                p = rank_sum_p(ours, peer)
                side = "+" if statistics.median(ours) > statistics.median(peer) else "-"
                cells.append(f"{statistics.median(ours):.3f} (p {p:.1e} {side})")
            print(f"| {sc} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
