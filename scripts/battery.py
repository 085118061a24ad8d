#!/usr/bin/env python3
"""The hardening battery of issue 25: the issue's reproducers, run against a
binary, each with what it must do; then kill -9 trials of writing commands.

    python3 scripts/battery.py [BIN] [--trials N]   # BIN: target/release/nmopso

Every case runs in a fresh temporary directory under a 1.5 GB address-space
limit (prlimit) and a 60 s deadline. A case passes when the run neither
panics, aborts nor times out, and its own check holds (exit code, one error
line, no partial output, no leftover temporary). Prints one line a case and
the totals; exit 1 if any case fails.
"""
import json
import os
import random
import re
import signal
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ARGS = sys.argv[1:]
TRIALS = int(ARGS.pop(ARGS.index("--trials") + 1)) if "--trials" in ARGS else 120
ARGS = [a for a in ARGS if a != "--trials"]
BIN = os.path.abspath(ARGS[0] if ARGS else os.path.join(ROOT, "target/release/nmopso"))
LIMIT = ["prlimit", "--as=1500000000"]


def run(cmd, cwd, stdin=None, stdout=subprocess.DEVNULL, timeout=60):
    """Run shell `cmd` (nmopso spelled N, or N4 under a 4 GB limit) in cwd:
    (code, stderr, seconds)."""
    cmd = cmd.replace("N4 ", f"prlimit --as=4000000000 {BIN} ")
    cmd = cmd.replace("N ", " ".join(LIMIT + [BIN]) + " ")
    start = time.monotonic()
    try:
        p = subprocess.run(["bash", "-c", cmd], cwd=cwd, stdin=stdin, stdout=stdout,
                           stderr=subprocess.PIPE, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None, "timeout", timeout
    return p.returncode, p.stderr.decode(errors="replace"), time.monotonic() - start


def front(d):
    run("N plan field --particles 10 --iterations 5 --quiet --out f.json", d)


def geo_with(d, **changes):
    s = json.load(open(os.path.join(ROOT, "scenarios/christmas-geo.json")))
    s.update(changes)
    json.dump(s, open(os.path.join(d, "geo.json"), "w"))


def temporaries(d):
    return [f for f in os.listdir(d) if re.fullmatch(r"\..+\.\d+(\.[A-Za-z0-9]{6})?\.tmp", f)]


def edit(path, change):
    text = open(path).read()
    open(path, "w").write(change(text))


def one_line(code, err, want):
    lines = err.strip().splitlines()
    return code == want and len(lines) == 1 and lines[0].startswith("error: ")


def ring(cx, cy, r, n):
    import math
    pts = [[cx + r * math.cos(2 * math.pi * k / n), cy + r * math.sin(2 * math.pi * k / n)]
           for k in range(n)]
    return pts + [pts[0]]


def case_zones_rings(d):
    # 10 rings x 10,000 vertices: a shell and 9 holes inside it.
    lon, lat = 105.59, -10.48
    rings = [ring(lon, lat, 0.02, 9_999)] + [
        ring(lon - 0.012 + 0.006 * (k % 5), lat - 0.004 + 0.008 * (k // 5), 0.002, 9_999)
        for k in range(9)]
    fc = {"type": "FeatureCollection", "features": [
        {"type": "Feature", "properties": {}, "geometry": {"type": "Polygon", "coordinates": rings}}]}
    json.dump(fc, open(os.path.join(d, "z.geojson"), "w"))
    geo_with(d, no_fly="z.geojson")
    return run("N validate geo.json", d)


CASES = [
    ("evaluate into /dev/full", lambda d: (front(d), run(
        "echo '[{\"waypoints\": [[50,50,10]]}]' > p.json; N evaluate field p.json > /dev/full", d))[1],
     lambda c, e, t, d: one_line(c, e, 1)),
    ("many paths into head -c1", lambda d: run(
        "python3 -c \"import json;print(json.dumps([{'waypoints':[[50,50,10]]}]*20000))\" > p.json;"
        " N evaluate field p.json | head -c1 >/dev/null; exit ${PIPESTATUS[0]}", d),
     lambda c, e, t, d: c == 0 and e == ""),
    ("--help into /dev/full", lambda d: run("N --help > /dev/full", d),
     lambda c, e, t, d: c == 1),
    ("--version into /dev/full", lambda d: run("N --version > /dev/full", d),
     lambda c, e, t, d: c == 1),
] + [
    (f"{what} from /dev/zero", (lambda cmd: lambda d: (front(d), run(cmd, d))[1])(cmd),
     lambda c, e, t, d: one_line(c, e, 2))
    for what, cmd in [
        ("sweep summarize", "N sweep summarize /dev/zero"),
        ("validate", "N validate /dev/zero"),
        ("--params", "N plan field --params /dev/zero --out o.json"),
        ("a front (render)", "N render /dev/zero"),
        ("a front (export)", "N export /dev/zero --geojson g.geojson"),
        ("evaluate's paths", "N evaluate field /dev/zero"),
        ("evaluate's stdin", "yes | N evaluate field -"),
        ("a sweep file", "N sweep /dev/zero --out r.jsonl"),
    ]
] + [
    ("a no_fly link to /dev/zero", lambda d: (os.symlink("/dev/zero", os.path.join(d, "z.geojson")),
                                              geo_with(d, no_fly="z.geojson"),
                                              run("N validate geo.json", d))[2],
     lambda c, e, t, d: one_line(c, e, 2)),
    ("a FIFO zone file", lambda d: (os.mkfifo(os.path.join(d, "z.geojson")),
                                    geo_with(d, no_fly="z.geojson"),
                                    run("N validate geo.json", d))[2],
     lambda c, e, t, d: one_line(c, e, 2)),
    ("a DEM linked to /dev/zero", lambda d: (os.symlink("/dev/zero", os.path.join(d, "z.tif")),
                                             geo_with(d, terrain={"dem": os.path.join(d, "z.tif")}),
                                             run("N validate geo.json", d))[2],
     lambda c, e, t, d: one_line(c, e, 2)),
    ("a UTF-8 BOM", lambda d: (open(os.path.join(d, "s.json"), "wb").write(
        b"\xef\xbb\xbf" + open(os.path.join(ROOT, "scenarios/field.json"), "rb").read()),
        run("N validate s.json", d))[1],
     lambda c, e, t, d: c == 0),
    ("two exports onto one file", lambda d: (front(d), open(os.path.join(d, "x.plan"), "w").write("old"),
                                             run("N export f.json --geojson x.plan --mission x.plan --force", d))[2],
     lambda c, e, t, d: one_line(c, e, 2) and open(os.path.join(d, "x.plan")).read() == "old"),
    ("a front with lat 1e308", lambda d: (
        run("N plan christmas-geo --particles 10 --iterations 3 --quiet --out g.json", d),
        edit(os.path.join(d, "g.json"),
             lambda t: re.sub(r'("origin":\s*\{\s*"lat":\s*)[-0-9.e]+', r"\g<1>1e308", t, count=1)),
        run("N export g.json --mission m.plan", d))[2],
     lambda c, e, t, d: one_line(c, e, 2) and not os.path.exists(os.path.join(d, "m.plan"))),
    ("sweep 1..1000 in 1000 steps", lambda d: (json.dump(
        {"scenarios": ["field"], "algorithms": ["nmopso"], "seeds": 1,
         "params": {"particles": [5], "iterations": {"from": 1, "to": 1000, "steps": 1000}}},
        open(os.path.join(d, "s.json"), "w")), run("N sweep s.json --out r.jsonl --shard 0/1000", d))[1],
     lambda c, e, t, d: c == 0),
    ("zones: 10 rings x 10,000 vertices", case_zones_rings,
     lambda c, e, t, d: c == 0 and t < 10),
    # 30,000,000 variables need about 2.4 GB: under 1.5 GB this is an abort.
    ("plan field 1000 particles x 10000 nodes", lambda d: run(
        "N4 plan field --particles 1000 --nodes 10000 --iterations 1 --out o.json", d),
     lambda c, e, t, d: c in (0, 2, 3) and t < 20),
    ("kill -9 render --svg, then render", lambda d: (
        front(d), run(f"{BIN} render f.json --svg --quiet & sleep 0.08; kill -9 $!; wait; "
                      f"ls -a; {BIN} render f.json --quiet", d))[1],
     lambda c, e, t, d: c == 0 and temporaries(d) == []),
]


def kill_trials(n):
    """n kill -9 trials: each target is afterwards absent, the old file or a
    whole new one; the next command leaves no temporary behind."""
    rng = random.Random(25)
    commands = [
        ("N plan christmas-3 --iterations 60 --quiet --out f.json", ["f.json"]),
        ("N render f.json --svg --quiet", ["top-view.png", "profile.png", "top-view.svg"]),
        ("N export f.json --mission m.plan --geojson g.geojson --force", ["m.plan", "g.geojson"]),
    ]
    failures = 0
    with tempfile.TemporaryDirectory() as d:
        run("N plan christmas-3 --iterations 20 --quiet --out f.json", d)
        for k in range(n):
            cmd, targets = commands[k % len(commands)]
            before = {t: open(os.path.join(d, t), "rb").read() for t in targets
                      if os.path.exists(os.path.join(d, t))}
            p = subprocess.Popen(cmd.replace("N ", BIN + " "), shell=True, cwd=d,
                                 stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                 preexec_fn=os.setsid)
            time.sleep(rng.uniform(0.0, 0.6))
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()
            for t in targets:
                path = os.path.join(d, t)
                if not os.path.exists(path):
                    continue
                data = open(path, "rb").read()
                whole = (data == before.get(t) or (t.endswith(".png") and data.endswith(b"IEND\xaeB`\x82"))
                         or (t.endswith(".svg") and data.rstrip().endswith(b"</svg>")))
                if not whole and not t.endswith((".png", ".svg")):
                    try:
                        json.loads(data)
                        whole = True
                    except ValueError:
                        pass
                if not whole:
                    failures += 1
                    print(f"  trial {k}: {t} is partial after kill -9 of {cmd}")
            run("N plan field --particles 5 --iterations 2 --quiet --out next.json", d)
            left = temporaries(d)
            if left:
                failures += 1
                print(f"  trial {k}: temporaries left after the next command: {left}")
    return failures


def main():
    passed = 0
    for name, make, check in CASES:
        with tempfile.TemporaryDirectory() as d:
            code, err, secs = make(d)
            crashed = code is None or code in (101, 134, 137) or "panicked" in err
            ok = not crashed and check(code, err, secs, d)
            passed += ok
            first = err.strip().splitlines()[0][:110] if err.strip() else ""
            print(f"{'ok  ' if ok else 'FAIL'} {name}: exit {code}, {secs:.2f} s  {first}")
    print(f"{passed} of {len(CASES)} cases pass")
    failures = kill_trials(TRIALS)
    print(f"kill -9 trials: {TRIALS - failures} of {TRIALS} clean")
    sys.exit(0 if passed == len(CASES) and failures == 0 else 1)


if __name__ == "__main__":
    main()
