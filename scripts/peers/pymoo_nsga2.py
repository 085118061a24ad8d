#!/usr/bin/env python3
"""pymoo's NSGA-II on an nmopso scenario, scored by `nmopso evaluate`.

Run by hand, not in CI (docs/RESULTS.md, "pymoo's NSGA-II"):

    python3 -m venv venv && venv/bin/pip install pymoo==0.6.2
    cargo build --release
    venv/bin/python scripts/peers/pymoo_nsga2.py christmas-3 --seed 1 \
        --out docs/results/pymoo/christmas-3.seed1.json

The problem is the one our Cartesian baselines search: 3 n variables
(x, y, h above ground of each interior node) in the map and the altitude
band, the same F1..F4. Each generation is scored by one `nmopso evaluate
--violation` call (the whole generation on stdin). Infeasible paths are
ranked by pymoo's constraint violation, which is `evaluate`'s `violation`:
how far segments are shorter than r_min, how deep they go into threats'
collision zones (S + R minus the distance to the axis), how far nodes are
outside the band, summed; 0 exactly when `evaluate` says the path is
feasible, positive otherwise. pymoo's constrained dominance never looks at
an infeasible path's objectives (given as 1 here). Nodes are put in order
along the start-goal line at initialisation, as our Cartesian encoding
arranges them (`src/cartesian.rs`). Population 50 (`--pop`) for as many
generations as the evaluation budget buys (`--evaluations`, default 66,783,
NMOPSO's at the paper budget; pymoo stops at the first generation that
reaches it: 66,800 evaluations, the count of our own NSGA-II).

Writes the final front (the feasible non-dominated members of the last
population: their decision vectors and their objectives as `evaluate`
gave them) and its hypervolume with respect to (1, 1, 1, 1), computed by
pymoo's HV (moocore, no normalisation: the objectives are already in
[0, 1], as for `nmopso`'s own hypervolume). `tests/peers.rs` evaluates
every committed front again through the crate and checks both the
objectives and, with `nmopso::metrics::hypervolume`, the hypervolume.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
import pymoo
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.core.problem import Problem
from pymoo.core.sampling import Sampling
from pymoo.indicators.hv import HV
from pymoo.optimize import minimize
from pymoo.termination import get_termination


def probe(binary, scenario):
    """The planning problem as a front file states it (map, band, start,
    goal) and the node count, from a tiny `nmopso plan`."""
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "probe.json")
        r = subprocess.run(
            [binary, "plan", scenario, "--particles", "4", "--iterations", "2",
             "--quiet", "--out", out],
            capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit(f"probe of {scenario} failed: {r.stderr.strip()}")
        with open(out) as f:
            front = json.load(f)
    return front["problem"], front["params"]["nodes"]


class PathProblem(Problem):
    def __init__(self, binary, scenario, p, nodes):
        (x0, x1), (y0, y1) = p["map"]
        h0, h1 = p["altitude_min"], p["altitude_max"]
        xl = np.tile([x0, y0, h0], nodes)
        xu = np.tile([x1, y1, h1], nodes)
        super().__init__(n_var=3 * nodes, n_obj=4, n_ieq_constr=1, xl=xl, xu=xu)
        self.binary, self.scenario = binary, scenario
        self.calls = 0

    def score(self, X):
        """`nmopso evaluate --violation` of the rows of X, in order."""
        entries = [{"cartesian": [float(v) for v in x]} for x in X]
        r = subprocess.run([self.binary, "evaluate", self.scenario, "-", "--violation"],
                           input=json.dumps(entries), capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit(f"nmopso evaluate failed: {r.stderr.strip()}")
        res = json.loads(r.stdout)
        assert len(res) == len(X)
        return res

    def _evaluate(self, X, out, *args, **kwargs):
        res = self.score(X)
        self.calls += len(X)
        for e in res:
            # The contract the constraint relies on.
            assert (e["violation"] == 0) == e["feasible"], e
        out["F"] = np.array([[1.0 if v is None else v for v in e["objectives"]]
                             for e in res])
        out["G"] = np.array([[e["violation"]] for e in res])


class AlongTheLine(Sampling):
    """Uniform in the bounds, nodes sorted by their projection on start-goal."""

    def __init__(self, start, goal):
        super().__init__()
        self.start, self.goal = np.array(start[:2]), np.array(goal[:2])

    def _do(self, problem, n_samples, *args, random_state=None, **kwargs):
        # pymoo 0.6.2 passes the run's seeded generator; 0.6.1 seeds np.random.
        rng = random_state if random_state is not None else np.random
        X = problem.xl + rng.random((n_samples, problem.n_var)) * (problem.xu - problem.xl)
        d = self.goal - self.start
        for x in X:
            nodes = x.reshape(-1, 3)
            order = np.argsort((nodes[:, :2] - self.start) @ d, kind="stable")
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
    t0 = time.time()
    p, nodes = probe(a.binary, a.scenario)
    problem = PathProblem(a.binary, a.scenario, p, nodes)
    algorithm = NSGA2(pop_size=a.pop, sampling=AlongTheLine(p["start"], p["goal"]))
    res = minimize(problem, algorithm, get_termination("n_eval", a.evaluations),
                   seed=a.seed, verbose=False)
    # res.opt: the feasible non-dominated members of the final population
    # (the least infeasible member when none is feasible).
    feasible = np.atleast_2d(res.opt.get("G"))[:, 0] <= 0
    X = np.atleast_2d(res.opt.get("X"))[feasible]
    F = np.atleast_2d(res.opt.get("F"))[feasible]
    hv = float(HV(ref_point=np.ones(4))(F)) if len(F) else 0.0
    result = {
        "format": "nmopso-peer/1",
        "peer": "pymoo NSGA2",
        "pymoo": pymoo.__version__,
        "scenario": a.scenario,
        "seed": a.seed,
        "population": a.pop,
        "generations": problem.calls // a.pop,
        "evaluations": problem.calls,
        "wall_seconds": round(time.time() - t0, 1),
        "hypervolume": hv,
        "front": [{"cartesian": [float(v) for v in x], "objectives": [float(v) for v in f]}
                  for x, f in zip(X, F)],
    }
    if a.out:
        tmp = a.out + ".tmp"
        with open(tmp, "w") as f:
            json.dump(result, f)
            f.write("\n")
        os.replace(tmp, a.out)
    print(f"{a.scenario} seed {a.seed}: HV {hv:.4f}, {len(F)} points, "
          f"{problem.calls} evaluations, {result['wall_seconds']} s", file=sys.stderr)


if __name__ == "__main__":
    main()
