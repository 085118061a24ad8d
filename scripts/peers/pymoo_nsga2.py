#!/usr/bin/env python3
"""pymoo's NSGA-II on an nmopso scenario, scored by `nmopso evaluate`.

Run by hand, not in CI (docs/RESULTS.md, "pymoo's NSGA-II"):

    python3 -m venv venv && venv/bin/pip install pymoo==0.6.1.5
    cargo build --release
    venv/bin/python scripts/peers/pymoo_nsga2.py christmas-3 --seed 1 \
        --out peers/christmas-3.seed1.json

The problem is the one our Cartesian baselines search: 3 n variables
(x, y, h above ground of each interior node) in the map and the altitude
band, the same F1..F4. Each generation is scored by one `nmopso evaluate`
call (whole generations at a time). Infeasible paths are ranked by pymoo's
constraint violation: how deep the path goes into threats' collision zones
(D + R minus the distance, summed over segment-threat pairs), plus how much
shorter than r_min its segments are, plus how far nodes leave the band;
computed here from the same geometry, and zero exactly when `evaluate` says
the path is feasible. Nodes are ordered along the start-goal line at
initialisation, as our Cartesian encoding arranges them. Population 50
(`--pop`) for as many generations as the evaluation budget buys
(`--evaluations`, default 66,783: NMOPSO's at the paper budget).

Writes the final non-dominated feasible objective vectors and their
hypervolume with respect to (1, 1, 1, 1) (computed by pymoo's HV).
"""

import argparse
import json
import math
import subprocess
import sys
import tempfile

import numpy as np
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.core.problem import Problem
from pymoo.core.sampling import Sampling
from pymoo.indicators.hv import HV
from pymoo.optimize import minimize
from pymoo.termination import get_termination


def probe(binary, scenario):
    """Start, goal (x, y, h), map, band, threats, D, nodes from a tiny plan."""
    with tempfile.TemporaryDirectory() as d:
        out = f"{d}/probe.json"
        subprocess.run(
            [binary, "plan", scenario, "--algorithm", "ga", "--particles", "4",
             "--iterations", "1", "--quiet", "--out", out],
            check=False, capture_output=True)
        front = json.load(open(out))
    p = front["problem"]
    nodes = len(front["solutions"][0]["waypoints"]) - 2 if front["solutions"] else 10
    return p, nodes


class PathProblem(Problem):
    def __init__(self, binary, scenario, p, nodes):
        (x0, x1), (y0, y1) = p["map"]
        h0, h1 = p["altitude_min"], p["altitude_max"]
        xl = np.tile([x0, y0, h0], nodes)
        xu = np.tile([x1, y1, h1], nodes)
        super().__init__(n_var=3 * nodes, n_obj=4, n_ieq_constr=1, xl=xl, xu=xu)
        self.binary, self.scenario, self.p, self.nodes = binary, scenario, p, nodes
        self.calls = 0

    def _evaluate(self, X, out, *args, **kwargs):
        entries = [{"cartesian": list(map(float, x))} for x in X]
        with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
            json.dump(entries, f)
            name = f.name
        r = subprocess.run([self.binary, "evaluate", self.scenario, name],
                           check=True, capture_output=True, text=True)
        res = json.loads(r.stdout)
        self.calls += len(X)
        F = np.array([[1.0 if v is None else v for v in e["objectives"]] for e in res])
        G = np.array([[0.0 if e["feasible"] else max(self.violation(x), 1e-9)]
                      for e, x in zip(res, X)])
        # An infeasible path's objectives do not rank it: its violation does.
        out["F"], out["G"] = F, G

    def violation(self, x):
        p = self.p
        pts = [p["start"][:2]] + [x[3 * k:3 * k + 2] for k in range(self.nodes)] + [p["goal"][:2]]
        v = 0.0
        for t in p["threats"]:
            reach = p["uav_size"] + t["radius"]
            for a, b in zip(pts, pts[1:]):
                d = seg_dist(t["x"], t["y"], a, b)
                v += max(0.0, reach - d)
        start = np.array(pts[0])
        goal = np.array(pts[-1])
        r_min = 3 * np.linalg.norm(goal - start) / self.nodes / 9
        for a, b in zip(pts, pts[1:]):
            v += max(0.0, r_min - math.dist(a, b))
        return v


def seg_dist(cx, cy, a, b):
    ax, ay = a
    bx, by = b
    dx, dy = bx - ax, by - ay
    l2 = dx * dx + dy * dy
    t = 0.0 if l2 == 0 else max(0.0, min(1.0, ((cx - ax) * dx + (cy - ay) * dy) / l2))
    return math.hypot(cx - ax - t * dx, cy - ay - t * dy)


class AlongTheLine(Sampling):
    """Uniform in the bounds, nodes sorted by their projection on start-goal."""

    def __init__(self, start, goal):
        super().__init__()
        self.start, self.goal = np.array(start[:2]), np.array(goal[:2])

    def _do(self, problem, n_samples, **kwargs):
        X = problem.xl + np.random.random((n_samples, problem.n_var)) * (problem.xu - problem.xl)
        d = self.goal - self.start
        for x in X:
            nodes = x.reshape(-1, 3)
            order = np.argsort((nodes[:, :2] - self.start) @ d)
            x[:] = nodes[order].reshape(-1)
        return X


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("scenario")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--pop", type=int, default=50)
    ap.add_argument("--evaluations", type=int, default=66783)
    ap.add_argument("--binary", default="target/release/nmopso")
    ap.add_argument("--out")
    a = ap.parse_args()
    p, nodes = probe(a.binary, a.scenario)
    problem = PathProblem(a.binary, a.scenario, p, nodes)
    algorithm = NSGA2(pop_size=a.pop, sampling=AlongTheLine(p["start"], p["goal"]))
    res = minimize(problem, algorithm, get_termination("n_eval", a.evaluations),
                   seed=a.seed, verbose=False)
    F = res.F if res.F is not None else np.zeros((0, 4))
    G = res.G if res.G is not None else np.zeros((0, 1))
    F = np.atleast_2d(F)[np.atleast_2d(G)[:, 0] <= 0]
    hv = float(HV(ref_point=np.ones(4))(F)) if len(F) else 0.0
    result = {"scenario": a.scenario, "seed": a.seed, "population": a.pop,
              "evaluations": problem.calls, "hypervolume": hv, "front": F.tolist()}
    text = json.dumps(result)
    if a.out:
        open(a.out, "w").write(text + "\n")
    print(f"{a.scenario} seed {a.seed}: HV {hv:.4f}, {len(F)} points, {problem.calls} evaluations",
          file=sys.stderr)


if __name__ == "__main__":
    main()
