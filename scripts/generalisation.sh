#!/usr/bin/env bash
# The generalisation study of docs/RESULTS.md ("Generalisation"): 20 rugged
# instances in four classes, each certified by the corridor search, and
# every algorithm of the study on seeds 1..5 at the paper budget, then
# the off-centre start and goal heights on christmas-1 and christmas-3.
# Usage: scripts/generalisation.sh [OUT]   (default: generalisation/)
# Env: NMOPSO (the binary, default nmopso on PATH); PER_CLASS (instances
# kept per class, default 5), HARD_SEEDS (default 1..5) and HEIGHT_SEEDS
# (default 1..10), smaller for a quick check of the script.
# Takes about 10 minutes on 2 cores. Needs python3 (for the summary).
set -euo pipefail
out=${1:-generalisation}
nmopso=${NMOPSO:-nmopso}
per_class=${PER_CLASS:-5}
hard_seeds=${HARD_SEEDS:-1..5}
height_seeds=${HEIGHT_SEEDS:-1..10}
mkdir -p "$out/hard" "$out/heights"
# Four classes by k mod 4; each keeps its first five instances (k = c,
# c + 4, ...) that the corridor search certifies solvable with the
# scenario's own 10 nodes; the others are listed as skipped.
: > "$out/hard/skipped.txt"
for c in 0 1 2 3; do
  case $c in
    0) opts="--threats 15 --check segments --relief 300" ;;
    1) opts="--threats 30" ;;
    2) opts="--threats 15 --band 30,120 --heights random --check segments --relief 300" ;;
    3) opts="--threats 30 --band 30,120 --heights random --zones 4 --check segments --relief 300" ;;
  esac
  kept=0
  k=$c
  [ "$k" = 0 ] && k=4
  while [ "$kept" -lt "$per_class" ]; do
    mkdir -p "$out/try"
    # shellcheck disable=SC2086
    verdict=$("$nmopso" scenarios generate --seed "$k" --class rugged $opts \
      --out "$out/try/rugged-$k.json" --certify)
    echo "rugged-$k: $verdict"
    if [ "${verdict%%:*}" = solvable ]; then
      mv "$out"/try/* "$out/hard/"
      kept=$((kept + 1))
    else
      echo "rugged-$k: $verdict" >> "$out/hard/skipped.txt"
      rm -f "$out"/try/*
    fi
    k=$((k + 4))
  done
done
"$nmopso" compare "$out"/hard/rugged-*.json --seeds "$hard_seeds" --quiet \
  --algorithms nmopso,nmopso-paper,ga,de,abc,nsga2,lattice --out "$out/hard-runs"
# Start and goal off the band's centre (100..200 m), the paper's model.
python3 - "$out/heights" <<'PY'
import json, subprocess, sys
out = sys.argv[1]
for base in ["christmas-1", "christmas-3"]:
    s = json.loads(subprocess.run(["cat", f"scenarios/{base}.json"], capture_output=True, text=True).stdout)
    for hs, hg in [(110, 110), (120, 180), (190, 160)]:
        t = dict(s, name=f"{base}-{hs}-{hg}")
        t["start"] = s["start"][:2] + [hs]
        t["goal"] = s["goal"][:2] + [hg]
        t["terrain"] = {"dem": s["terrain"]["dem"]}
        json.dump(t, open(f"{out}/{t['name']}.json", "w"), indent=1)
PY
"$nmopso" compare "$out"/heights/*.json christmas-1 christmas-2 christmas-3 christmas-4 \
  --seeds "$height_seeds" --quiet --algorithms nmopso,nmopso-paper --out "$out/heights-runs"
echo "tables: $out/hard-runs/compare.md, $out/heights-runs/compare.md"
