#!/usr/bin/env bash
# Regenerates docs/RESULTS.md, every table and picture in it, from this
# build: the comparison with the baselines, pymoo's NSGA-II beside the two
# NMOPSOs, the ablation, the generated scenarios, the segment check and the
# generalisation study. Nothing in the page is written by hand; the reading
# of an earlier run is docs/results-analysis.md.
#
#   scripts/results.sh [OUT]        (from the crate's root; OUT: results-run/)
#
# Env, for a quick check of the script (the page then says what was run):
#   SEEDS          seeds of the comparison and the ablation (default 30)
#   GENERATED      generated scenarios of the out-of-sample ablation (10)
#   SEGMENT_SEEDS  seeds of the segment-check comparison (10)
#   PER_CLASS, HARD_SEEDS, HEIGHT_SEEDS  of scripts/generalisation.sh (5, 1..5, 1..10)
#   SCENARIOS      the comparison's scenarios (christmas-1 .. christmas-4)
#
# At the defaults it takes about 20 to 30 minutes of CPU (2 cores: 15 to 20
# minutes of wall clock on an idle machine). Needs cargo and python3 (the
# standard library only); pymoo is not run: its committed runs in
# docs/results/pymoo are summarised (scripts/peers/pymoo_nsga2.py makes them,
# hours of work, see the page).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-results-run}
seeds=${SEEDS:-30}
generated=${GENERATED:-10}
segment_seeds=${SEGMENT_SEEDS:-10}
scenarios=${SCENARIOS:-christmas-1 christmas-2 christmas-3 christmas-4}
target=${CARGO_TARGET_DIR:-target}
nmopso=$target/release/nmopso
page=docs/RESULTS.md

cargo build --release --bin nmopso --example ablation
rm -rf "$out"
mkdir -p "$out"
started=$(date -u +%Y-%m-%dT%H:%MZ)
commit=$(git rev-parse --short HEAD)
[ -z "$(git status --porcelain --untracked-files=no)" ] || commit="$commit with local changes"
t0=$(date +%s)
step() { echo "== $*" >&2; }

step "compare: $scenarios, every algorithm, seeds 1..$seeds"
# shellcheck disable=SC2086
"$nmopso" compare $scenarios --algorithms all --seeds "1..$seeds" --quiet --out "$out/compare"

step "the 3D view: christmas-3, seed 1"
"$nmopso" plan christmas-3 --seed 1 --quiet --out "$out/c3.front.json"
"$nmopso" render "$out/c3.front.json" --out-dir "$out/render" >/dev/null

step "pymoo's committed runs beside the two NMOPSOs"
python3 scripts/peers/summarize.py docs/results/pymoo --binary "$nmopso" > "$out/pymoo.md"

step "ablation: christmas-1 .. christmas-4, seeds 1..$seeds"
"$target/release/examples/ablation" --seeds "$seeds" \
  --scenarios christmas-1,christmas-2,christmas-3,christmas-4 \
  --variant exact_grid=1 --variant level=0,level_start=1 --variant restart=1 \
  --variant level=0 --variant level=0.05,level_start=1,restart=1,exact_grid=1 \
  --variant level=0,level_start=1,restart=1 --variant level=0,level_start=1,exact_grid=1 \
  --variant improved > "$out/ablation.md"

step "ablation: $generated generated scenarios, seeds 1..$seeds"
"$target/release/examples/ablation" --seeds "$seeds" --generated "$generated" \
  --variant improved > "$out/generated.md"

step "the segment check: christmas-N with \"terrain_check\": \"segments\", seeds 1..$segment_seeds"
mkdir -p "$out/segments"
python3 - "$out/segments" <<'PY'
import json, sys
for n in range(1, 5):
    s = json.load(open(f"scenarios/christmas-{n}.json"))
    s["terrain_check"] = "segments"
    s["name"] = f"christmas-{n}-segments"
    json.dump(s, open(f"{sys.argv[1]}/christmas-{n}-segments.json", "w"), indent=1)
PY
"$nmopso" compare "$out"/segments/christmas-{1,2,3,4}-segments.json --data-dir data \
  --algorithms nmopso,nmopso-paper,nsga2,ga --seeds "1..$segment_seeds" --quiet \
  --out "$out/compare-segments"

step "the generalisation study (scripts/generalisation.sh)"
NMOPSO=$nmopso scripts/generalisation.sh "$out/generalisation" > "$out/generalisation.log"

wall=$(( $(date +%s) - t0 ))
step "writing $page"
mkdir -p docs/results
cp "$out"/compare/convergence-*.svg "$out"/compare/top-view-*.svg docs/results/
cp "$out/render/christmas-3-3d.png" docs/results/3d-view-christmas-3.png
python3 - "$out" "$page" <<PY
import glob, os, re, subprocess, sys
out, page = sys.argv[1], sys.argv[2]
def read(p): return open(os.path.join(out, p)).read().strip()
def git(*a): return subprocess.run(["git", *a], capture_output=True, text=True).stdout.strip()
def shift(md, title=True, pictures=True):
    """Part of a compare.md: headings one level down, without its title line,
    its pictures in docs/results (or left out)."""
    lines = md.split("\n")[1 if title else 0:]
    lines = [("#" + l) if l.startswith("#") else l for l in lines]
    if not pictures:
        lines = [l for l in lines if not l.startswith("![")]
    md = re.sub(r"\n{3,}", "\n\n", "\n".join(lines)).strip()
    return re.sub(r"\]\(((?:convergence|top-view)-[^)]*)\)", lambda m: "](results/" + m.group(1) + ")", md)
def section(md, title):
    """The part of a compare.md under its '## <title>...' heading."""
    m = re.search(r"^## " + re.escape(title) + r".*?(?=^## |\Z)", md, re.S | re.M)
    return m.group(0).strip() if m else ""
commit = "$commit"
version = subprocess.run(["$nmopso", "--version"], capture_output=True, text=True).stdout.strip()
cpu = ""
try:
    cpu = [l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")][0]
except Exception:
    pass
def tidy(md):
    """A blank line before and after every table, so that Markdown ends it."""
    out, prev = [], False
    for l in md.split("\n"):
        row = l.startswith("|")
        if out and row != prev and out[-1] != "" and l != "":
            out.append("")
        out.append(l)
        prev = row
    return "\n".join(out)
pymoo, ablation, generated = tidy(read("pymoo.md")), tidy(read("ablation.md")), tidy(read("generated.md"))
skipped = read("generalisation/hard/skipped.txt") or "(none)"
gen = shift(section(read("compare-segments/compare.md"), "Hypervolume"), title=False, pictures=False)
hard = shift(section(read("generalisation/hard-runs/compare.md"), "Hypervolume"), title=False, pictures=False)
heights = shift(section(read("generalisation/heights-runs/compare.md"), "Hypervolume"), title=False, pictures=False)
comparison = shift(read("compare/compare.md"))
tops = "\n".join(f"![top view, {os.path.basename(p)[9:-4]}](results/{os.path.basename(p)})" for p in sorted(glob.glob(os.path.join(out, "compare/top-view-*.svg"))))
text = f"""# Results: NMOPSO against the paper's baselines

Generated by \`scripts/results.sh\` on $started, at commit {commit}
({version}), in $wall s of wall clock on {os.cpu_count()} cores ({cpu}),
RAYON_NUM_THREADS=${RAYON_NUM_THREADS:-unset}.
Settings: comparison and ablation seeds 1..$seeds, $generated generated
scenarios, segment check seeds 1..$segment_seeds, generalisation
PER_CLASS=${PER_CLASS:-5} HARD_SEEDS=${HARD_SEEDS:-1..5} HEIGHT_SEEDS=${HEIGHT_SEEDS:-1..10}.
Do not edit it by hand: rerun

\`\`\`sh
scripts/results.sh      # from the crate's root; the run's files go to results-run/
\`\`\`

Every run is deterministic: the same build gives the same fronts and tables
on any number of threads; only the times differ. What the numbers say, read
off an earlier run (its figures are that run's, not these), is in
[results-analysis.md](results-analysis.md); how the comparison is set up (the
baselines, their settings, the budget) is in
[comparisons.md](comparisons.md).

Two NMOPSOs are in the tables: **NMOPSO** is \`nmopso\`, the improved
default, and **NMOPSO (paper)** is \`nmopso-paper\`, the SPEC's algorithm.
Hypervolume is against the reference point (1, 1, 1, 1), higher is better;
a run with no feasible path counts as 0. \`p\` is the two-sided Wilcoxon
rank-sum test of the per-seed hypervolumes.

Figures quoted, not rerun here: the authors' MATLAB code under GNU Octave
(SPEC section 3) has median hypervolumes 0.750 / 0.936 / 0.863 / 0.787 on
christmas-1 / 2 / 3 / 4; the issue's pymoo 0.6 NSGA-II figures are
0.656 / 0.721 / 0.837 / 0.800 (ten runs) and 0.759 / 0.705 / 0.816 / 0.759
(seeds 1..5).

## The comparison

\`nmopso compare $scenarios --algorithms all --seeds 1..$seeds\`: the
paper's budget (swarm 100, 500 iterations, repository 50) with equal
cost-function evaluations, the terrain checked at the nodes (the paper's
model).

{comparison}

### Top views

Per scenario, each algorithm's chosen path (its median-hypervolume run's
lowest-F member), \`DIR/top-view-<scenario>.svg\` of the comparison:

{tops}

### 3D view

One christmas-3 front (\`nmopso plan christmas-3 --seed 1\`, then
\`nmopso render\`), the paper's "3D view of the paths":

![3D view, christmas-3](results/3d-view-christmas-3.png)

## pymoo's NSGA-II

pymoo's \`NSGA2\` (pymoo 0.6.2, its defaults) on our problem through
\`nmopso evaluate --violation\` (\`scripts/peers/pymoo_nsga2.py\`; its
committed runs in \`docs/results/pymoo\` are not rerun here), beside the two
NMOPSOs planned on the same seeds by this build
(\`python3 scripts/peers/summarize.py docs/results/pymoo\`); \`+\` marks a
median above pymoo's:

{pymoo}

## Ablation of the improved variant

Each row switches on the changes named over \`nmopso-paper\`
(\`optim::nmopso::Variant\`; \`improved\` is the default \`nmopso\`), paper
budget, seeds 1..$seeds, terrain checked at the nodes; median hypervolume
and p against \`nmopso-paper\`
(\`cargo run --release --example ablation -- --seeds $seeds --scenarios ...\`,
the variants as in \`scripts/results.sh\`):

{ablation}

### Out of sample: generated scenarios

\`generated-1\` .. \`generated-$generated\` (\`nmopso scenarios generate --seed K\`:
the DEM of christmas-1 for even K, christmas-3 for odd), none of them used
to choose the changes
(\`cargo run --release --example ablation -- --seeds $seeds --generated $generated --variant improved\`):

{generated}

### The segment check

christmas-1 .. christmas-4 with \`"terrain_check": "segments"\` (every point
of every segment in the band), seeds 1..$segment_seeds, equal evaluations:

{gen}

## Generalisation (issue 23): off-centre heights and rugged, cluttered maps

\`scripts/generalisation.sh\`: rugged instances in four classes by
\`k mod 4\` (0: 15 threats, relief 300 m, band 100..200, segments check;
1: 30 threats, relief 1,200 m, nodes check; 2: 15 threats, relief 300 m,
band 30..120, random start and goal heights, segments check; 3: as 2 with 30
threats and 4 no-fly zones), each class's first instances that
\`--certify\` calls \`solvable\`, every algorithm of the study on them.

Skipped instances (not \`solvable\`):

\`\`\`text
{skipped}
\`\`\`

{hard}

### Start and goal off the band's centre

christmas-1 and christmas-3 with start / goal heights 110 / 110, 120 / 180
and 190 / 160 m (band 100..200, nodes check), beside the four built-ins:

{heights}
"""
open(page, "w").write(text.rstrip() + "\n")
PY
echo "wrote $page (the run's files are in $out)" >&2
