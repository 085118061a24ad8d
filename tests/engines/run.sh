#!/usr/bin/env bash
# Sweeps on real engines: GNU parallel on this host and a Slurm job array on
# a one-node cluster that this script starts, each running the command that
# docs/sweeps.md shows (taken from it between its HTML-comment markers, so
# the two cannot drift), each checked run for run against the unsharded sweep.
#
#   bash tests/engines/run.sh /path/to/nmopso
#
# Installs GNU parallel, Slurm and MUNGE from Debian when missing (root only:
# `apt-get update` once, then `apt-get install -y parallel slurm-wlm munge`).
# Exit status: 0 passed; 77 skipped (an engine could not be installed or
# started: a line "skipped: <reason>" says which); anything else failed.
# Every daemon it starts is stopped by its pid when it exits, however it exits.
# The work directory is removed when everything passed, kept otherwise.
set -euo pipefail

if [ $# -ne 1 ]; then
  echo "usage: bash tests/engines/run.sh /path/to/nmopso" >&2
  exit 2
fi
bin=$(realpath "$1")
[ -x "$bin" ] || { echo "not an executable: $1" >&2; exit 2; }
# The scripts live in docs/sweeps.md (the README links there).
readme=$(cd "$(dirname "$0")/../.." && pwd)/docs/sweeps.md
[ -f "$readme" ] || { echo "docs/sweeps.md not found at $readme" >&2; exit 2; }
# The page's lines call `nmopso`: the binary under test comes first on PATH.
PATH="$(dirname "$bin"):$PATH"
export PATH
unset NMOPSO_DATA_DIR RAYON_NUM_THREADS

# The sweep: 2 kappas x 100 seeds = 200 runs on the built-in flat `field`,
# 100 particles x 200 iterations (about 50 ms of one core each, so a shard of
# 50 runs lasts long enough to be killed partway).
runs=200
shards=4
per_shard=$((runs / shards))
sweep_json='{"scenarios": ["field"], "seeds": "1..100",
  "params": {"particles": [100], "iterations": [200], "kappa": [1, 2]}}'
poll_timeout=${ENGINES_TIMEOUT:-300} # seconds, for every wait on Slurm

t_start=$(date +%s.%N)
log() { printf 'engines: %s\n' "$*"; }
die() { log "FAILED: $*"; exit 1; }
skipped=()
skip() { skipped+=("$1"); log "skipped: $1"; }
since() { awk -v a="$1" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }'; }
rate() { awk -v n="$1" -v s="$2" 'BEGIN { printf "%.1f", n / s }'; }
load() { cut -d ' ' -f 1 /proc/loadavg; }
# timed CMD...: run CMD; set $wall and $cpu (seconds, CMD and its children).
timed() {
  local TIMEFORMAT='%R %U %S' t
  exec 3>&1 4>&2
  t=$({ time "$@" 1>&3 2>&4; } 2>&1) || return
  exec 3>&- 4>&-
  read -r wall cpu < <(tail -n 1 <<<"$t" | awk '{ printf "%.1f %.1f\n", $1, $2 + $3 }')
}

# --- the engines -------------------------------------------------------------
missing=()
command -v parallel >/dev/null || missing+=(parallel)
for c in slurmctld slurmd sbatch squeue scancel scontrol sinfo; do
  command -v "$c" >/dev/null || { missing+=(slurm-wlm); break; }
done
for c in munged munge unmunge; do
  command -v "$c" >/dev/null || { missing+=(munge); break; }
done
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" -ne 0 ]; then
    log "not root: cannot install ${missing[*]}"
  else
    log "installing ${missing[*]} (apt-get)"
    if ! { apt-get update -q && DEBIAN_FRONTEND=noninteractive \
        apt-get install -y -q parallel slurm-wlm munge; } \
        >"${TMPDIR:-/tmp}/nmopso-engines-apt.$$.log" 2>&1; then
      log "apt-get failed; its last lines:"
      tail -n 5 "${TMPDIR:-/tmp}/nmopso-engines-apt.$$.log" | sed 's/^/  /'
    fi
    rm -f "${TMPDIR:-/tmp}/nmopso-engines-apt.$$.log"
  fi
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/nmopso-engines.XXXXXX")
pids=()   # daemons started here, stopped in this order reversed
passed=0
cleanup() {
  local rc=$?
  set +e
  if [ -n "${SLURM_CONF:-}" ] && [ -n "${ctld_pid:-}" ]; then
    # No job of this cluster may outlive it: cancel them all, wait (bounded).
    scancel --quiet --full --user="$(id -un)" 2>/dev/null
    for _ in $(seq 50); do
      [ -z "$(squeue -h -o %i 2>/dev/null)" ] && break
      sleep 0.2
    done
  fi
  local i
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
    kill "${pids[i]}" 2>/dev/null
    for _ in $(seq 50); do
      kill -0 "${pids[i]}" 2>/dev/null || break
      sleep 0.2
    done
    kill -KILL "${pids[i]}" 2>/dev/null
    wait "${pids[i]}" 2>/dev/null
  done
  if [ "$passed" = 1 ]; then
    rm -rf "$work"
  else
    log "work directory kept: $work"
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# A block of docs/sweeps.md between <!-- NAME:begin --> and <!-- NAME:end -->,
# without its code fences.
extract() {
  awk -v b="<!-- $1:begin -->" -v e="<!-- $1:end -->" '
    $0 == b { on = 1; next }
    $0 == e { on = 0; found = 1; next }
    on && !/^```/ { print }
    END { exit !found }' "$readme"
}

# A results file as comparable text: one record a line, the timing field
# (the only one two runs of the same id may differ in) removed, sorted by run
# id (every line starts with it).
normalise() {
  sed -E 's/,"wall_seconds":[^,}]*//' "$@" | LC_ALL=C sort
}
# A summary CSV without its wall_seconds columns.
strip_wall() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i !~ /^wall_seconds/) keep[++n] = i }
    { s = ""; for (j = 1; j <= n; j++) s = s (j > 1 ? "," : "") $keep[j]; print s }' "$1"
}

# Shards DIR/results-0..3.jsonl against the unsharded sweep, run for run.
check_merged() {
  local dir=$1 what=$2 k n
  for ((k = 0; k < shards; k++)); do
    [ -f "$dir/results-$k.jsonl" ] || die "$what: no results-$k.jsonl"
    n=$(wc -l <"$dir/results-$k.jsonl")
    [ "$n" -eq "$per_shard" ] || die "$what: results-$k.jsonl has $n lines, not $per_shard"
    [ -z "$(tail -c 1 "$dir/results-$k.jsonl")" ] || die "$what: results-$k.jsonl ends in a torn line"
  done
  normalise "$dir"/results-*.jsonl >"$dir/merged.norm"
  if ! cmp -s "$work/ref.norm" "$dir/merged.norm"; then
    diff "$work/ref.norm" "$dir/merged.norm" | head -n 6 | cut -c 1-300
    die "$what: the shards' records differ from the unsharded sweep's"
  fi
  # summarize merges the shards; grouped by every swept field, one row is one
  # run, so its table must be the unsharded table exactly (timing aside).
  nmopso sweep summarize "$dir"/results-*.jsonl --by kappa,seed --quiet --out "$dir/merged.csv"
  cmp -s <(strip_wall "$work/ref.csv") <(strip_wall "$dir/merged.csv") ||
    die "$what: summarize of the shards differs from that of the unsharded sweep"
  # And summarize's own check: the same run ids with the same results.
  local note
  note=$(nmopso sweep summarize "$work/ref.jsonl" "$dir"/results-*.jsonl 2>&1 >/dev/null)
  [ "$note" = "$runs runs from $((shards + 1)) files ($runs duplicate lines merged)" ] ||
    die "$what: summarize of unsharded + shards said: $note"
}

# --- the unsharded sweep, one worker -----------------------------------------
printf '%s\n' "$sweep_json" >"$work/sweep.json"
log "load average $(load) at the start (2 workers is all the cores of a 2-core machine)"
unsharded() ( cd "$work" && RAYON_NUM_THREADS=1 nmopso sweep sweep.json --quiet --out ref.jsonl )
timed unsharded
[ "$(wc -l <"$work/ref.jsonl")" -eq "$runs" ] || die "the unsharded sweep did not make $runs lines"
normalise "$work/ref.jsonl" >"$work/ref.norm"
grep -q wall_seconds "$work/ref.norm" && die "normalise left a wall_seconds field"
[ -z "$(cut -d, -f1 "$work/ref.norm" | uniq -d)" ] || die "a run id twice in the unsharded sweep"
grep -q '"error"' "$work/ref.norm" && die "a run of the unsharded sweep found no feasible start"
nmopso sweep summarize "$work/ref.jsonl" --by kappa,seed --quiet --out "$work/ref.csv"
log "unsharded, 1 worker (RAYON_NUM_THREADS=1): $runs runs in $wall s = $(rate $runs "$wall") runs/s ($cpu s of CPU)"

# --- GNU parallel --------------------------------------------------------------
if ! command -v parallel >/dev/null; then
  skip "GNU parallel is not installed and could not be installed"
else
  line=$(extract gnu-parallel-local) || die "docs/sweeps.md has no gnu-parallel-local block"
  case $line in *"parallel -j 2 "*) ;; *) die "docs/sweeps.md's GNU parallel line is not -j 2: $line" ;; esac
  mkdir -p "$work/parallel/home"
  cp "$work/sweep.json" "$work/parallel/"
  touch "$work/parallel/home/will-cite" # no citation notice, nothing in ~/.parallel
  printf '%s\n' "$line" >"$work/parallel/run.sh"
  readme_line() ( cd "$work/parallel" && PARALLEL_HOME="$work/parallel/home" bash run.sh </dev/null )
  timed readme_line || die "GNU parallel: docs/sweeps.md's line failed"
  check_merged "$work/parallel" "GNU parallel"
  log "GNU parallel -j 2, $shards shards: $runs runs in $wall s = $(rate $runs "$wall") runs/s ($cpu s of CPU); merged = unsharded, run for run"
fi

# --- Slurm ---------------------------------------------------------------------
start_slurm() {
  if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
    skip "Slurm or MUNGE is not installed and could not be installed"
    return 1
  fi
  if [ "$(id -u)" -ne 0 ]; then
    skip "the one-node Slurm cluster runs slurmd as root; not root"
    return 1
  fi
  local s=$work/slurm
  mkdir -p "$s/state" "$s/spool" "$s/jobs"
  # munged wants every directory above its socket searchable by all.
  chmod 711 "$work" "$s"
  # MUNGE with a key of its own, on a socket of its own.
  dd if=/dev/urandom of="$s/munge.key" bs=1024 count=1 status=none
  chmod 600 "$s/munge.key"
  munged -F --key-file="$s/munge.key" --socket="$s/munge.socket" \
    --pid-file="$s/munged.pid" --log-file="$s/munged.log" --seed-file="$s/munged.seed" \
    >"$s/munged.out" 2>&1 &
  pids+=($!)
  local ok=0
  for _ in $(seq 50); do
    if [ -S "$s/munge.socket" ] && munge -n -S "$s/munge.socket" | unmunge -S "$s/munge.socket" >/dev/null 2>&1; then
      ok=1
      break
    fi
    kill -0 "${pids[-1]}" 2>/dev/null || break
    sleep 0.2
  done
  if [ $ok = 0 ]; then
    skip "munged did not start: $(tail -n 2 "$s/munged.out" "$s/munged.log" 2>/dev/null | tr '\n' ' ')"
    return 1
  fi
  # Two free ports on the loopback (nothing answers on them).
  local ports=() p
  while [ ${#ports[@]} -lt 2 ]; do
    p=$((20000 + RANDOM % 40000))
    if ! (exec 3<>"/dev/tcp/127.0.0.1/$p") 2>/dev/null && [[ " ${ports[*]} " != *" $p "* ]]; then
      ports+=("$p")
    fi
  done
  # The node as slurmd sees this machine (CPUs, sockets, cores, memory).
  local node
  node=$(slurmd -C | head -n 1 | sed -E 's/^NodeName=[^ ]+/NodeName=localhost NodeAddr=127.0.0.1/')
  cat >"$s/slurm.conf" <<EOF
ClusterName=nmopso-engines
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=${ports[0]}
SlurmdPort=${ports[1]}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$s/munge.socket
StateSaveLocation=$s/state
SlurmdSpoolDir=$s/spool
SlurmctldPidFile=$s/slurmctld.pid
SlurmdPidFile=$s/slurmd.pid
SlurmctldLogFile=$s/slurmctld.log
SlurmdLogFile=$s/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SwitchType=switch/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MinJobAge=600
KillWait=5
MailProg=/bin/true
$node State=UNKNOWN
PartitionName=engines Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
  export SLURM_CONF=$s/slurm.conf
  slurmctld -D -f "$SLURM_CONF" >"$s/slurmctld.out" 2>&1 &
  ctld_pid=$!
  pids+=("$ctld_pid")
  slurmd -D -f "$SLURM_CONF" -N localhost >"$s/slurmd.out" 2>&1 &
  pids+=($!)
  local state=""
  for _ in $(seq 150); do
    state=$(sinfo -h -n localhost -o %t 2>/dev/null || true)
    [ "$state" = idle ] && return 0
    sleep 0.2
  done
  skip "the Slurm node is not idle after 30 s (state '${state:-none}'): $(grep -hE 'error|fatal' "$s/slurmctld.log" "$s/slurmd.log" 2>/dev/null | grep -v pmix | tail -n 2 | tr '\n' ' ')"
  return 1
}

# "TASK STATE EXITCODE" for every task of array job $1 (pending ones aggregated).
tasks() {
  scontrol show job -o "$1" | sed -E 's/.* ArrayTaskId=([^ ]+) .* JobState=([^ ]+) .* ExitCode=([^ ]+) .*/\1 \2 \3/'
}
# Wait (bounded) until no task of job $1 is pending or running.
wait_job() {
  local t0 state
  t0=$(date +%s)
  while :; do
    state=$(tasks "$1" | awk '$2 ~ /^(PENDING|CONFIGURING|RUNNING|COMPLETING|SUSPENDED|REQUEUED|RESIZING)$/')
    [ -z "$state" ] && return 0
    [ $(($(date +%s) - t0)) -lt "$poll_timeout" ] || die "Slurm: job $1 not done after $poll_timeout s: $state"
    sleep 0.2
  done
}

if start_slurm; then
  s=$work/slurm
  jobs=$s/jobs
  extract slurm-array-script >"$jobs/sweep.sbatch" || die "docs/sweeps.md has no slurm-array-script block"
  head -n 1 "$jobs/sweep.sbatch" | grep -q '^#!' || die "docs/sweeps.md's Slurm script does not start with #!"
  cp "$work/sweep.json" "$jobs/"
  cd "$jobs"
  # The page's script, 4 tasks of 1 CPU; its argument is the shard count.
  t0=$(date +%s.%N)
  job=$(sbatch --parsable --array=0-$((shards - 1)) --cpus-per-task=1 sweep.sbatch "$shards")
  job=${job%%;*}
  log "Slurm: submitted docs/sweeps.md's script as array job $job (--array=0-$((shards - 1)) --cpus-per-task=1)"
  # Kill one task partway: the first running task seen with some of its runs done.
  killed="" done_before=0 t_kill=$(date +%s)
  while [ -z "$killed" ]; do
    while read -r k st _; do
      if [ "$st" != RUNNING ] || [ ! -f "results-$k.jsonl" ]; then continue; fi
      n=$(wc -l <"results-$k.jsonl")
      if [ "$n" -ge 3 ] && [ "$n" -lt $((per_shard - 5)) ]; then
        scancel "${job}_$k"
        killed=$k done_before=$n
        break
      fi
    done < <(tasks "$job")
    [ -n "$killed" ] && break
    [ -z "$(tasks "$job" | awk '$2 == "RUNNING" || $2 == "PENDING"')" ] &&
      die "Slurm: every task ended before one could be caught partway (shards too fast?)"
    [ $(($(date +%s) - t_kill)) -lt "$poll_timeout" ] || die "Slurm: no task ran within $poll_timeout s"
    sleep 0.1
  done
  wait_job "$job"
  t_slurm=$(since "$t0")
  while read -r k st code; do
    if [ "$k" = "$killed" ]; then
      [ "$st" = CANCELLED ] || die "Slurm: task $k was cancelled but is $st"
    else
      [ "$st $code" = "COMPLETED 0:0" ] || die "Slurm: task $k is $st, exit code $code: $(cat slurm-"${job}_$k".out)"
    fi
  done < <(tasks "$job")
  left=$(wc -l <"results-$killed.jsonl")
  [ "$left" -lt "$per_shard" ] || die "Slurm: task $killed finished all its runs before the kill took"
  log "Slurm: cancelled task $killed with $done_before of its $per_shard runs written ($left when it died); the other tasks completed"
  # What the killed task left, whole lines only: the resubmission must keep it.
  head -n "$left" "results-$killed.jsonl" >"$s/kept-$killed.jsonl"
  t1=$(date +%s.%N)
  job2=$(sbatch --parsable --array="$killed" --cpus-per-task=1 sweep.sbatch "$shards")
  job2=${job2%%;*}
  wait_job "$job2"
  t_resub=$(since "$t1")
  read -r _ st code < <(tasks "$job2")
  [ "$st $code" = "COMPLETED 0:0" ] || die "Slurm: the resubmitted task is $st, exit code $code: $(cat slurm-"${job2}_$killed".out)"
  cmp -s "$s/kept-$killed.jsonl" <(head -c "$(wc -c <"$s/kept-$killed.jsonl")" "results-$killed.jsonl") ||
    die "Slurm: the resubmitted task did not keep the lines already written"
  # --quiet prints only errors: every task's output is empty but the
  # cancelled one's, which has slurmstepd's note and nothing from nmopso.
  for f in slurm-*.out; do
    if [ "$f" = "slurm-${job}_$killed.out" ]; then
      grep -q CANCELLED "$f" || die "Slurm: $f does not tell of the cancel: $(head -c 500 "$f")"
      grep -qv -e CANCELLED -e '^Terminated$' "$f" && die "Slurm: $f: $(head -c 500 "$f")"
    else
      [ -s "$f" ] && die "Slurm: $f is not empty: $(head -c 500 "$f")"
    fi
  done
  check_merged "$jobs" "Slurm"
  log "Slurm: resubmitted task $killed (job $job2, $t_resub s) resumed: $((per_shard - $(wc -l <"$s/kept-$killed.jsonl"))) runs made, the rest kept"
  log "Slurm: array of $shards tasks, 2 at a time on 2 CPUs: $t_slurm s until all ended (one cancelled); merged = unsharded, run for run"
  cd "$work"
fi

log "total $(since "$t_start") s, load average $(load) at the end"
if [ ${#skipped[@]} -gt 0 ]; then
  passed=1
  printf 'skipped: %s\n' "${skipped[@]}"
  exit 77
fi
passed=1
log "passed"
