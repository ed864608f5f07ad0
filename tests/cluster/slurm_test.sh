#!/usr/bin/env bash
# A sweep on a live Slurm scheduler (docs/sweeps.md "On a Slurm cluster"): installs Slurm and
# MUNGE when missing, starts a single-node cluster on localhost from a temporary folder (munged,
# slurmctld, slurmd on their own ports and socket, configured there only: no system service
# started, no file of /etc written by the test), submits a sweep through `quadsmc slurm` as a
# 4-task array plus its merge job, and compares the merged samples.csv and summary.json byte
# for byte with one `quadsmc sweep` process; then submits it again, cancels one task midway,
# resubmits it (it resumes from its journal) and compares again; in that submission another
# task is requeued midway (scontrol requeue) and resumes too. Then a small tuning goes through
# `quadsmc tune --slurm` as one exclusive job, is requeued midway, resumes from its histories,
# and its tuned.toml, tune.json and every history.csv are compared byte for byte with one
# `quadsmc tune` process. The cluster is stopped and its folder removed whatever happens.
#
#   bash tests/cluster/slurm_test.sh [QUADSMC]      (default $QUADSMC or build/release/app/quadsmc)
#
# Exit 0 passed, or skipped with a message (not root; a slurmctld already runs here); 1 failed.
# Not a ctest test: it installs packages and runs daemons as root (.ci/run calls it).
set -euo pipefail

ROOT=$(cd "$(dirname "$0")/../.." && pwd)
QUADSMC=${1:-${QUADSMC:-${ROOT}/build/release/app/quadsmc}}
SCENARIO=${ROOT}/scenarios/paper-robustness.toml
# 800 paper flights x 3 controllers, 7 to 13 s per 200-sample task on one core (idle to loaded):
# long enough to stop a task midway, short enough for the whole test to take about two minutes.
SETS=(--set sweep.samples=800 --set sweep.bootstrap=200)
SHARDS=4
WAIT_S=240          # the most any submission may take to finish
CANCELLED_TASK=1    # the task cancelled midway in the second submission
REQUEUED_TASK=2     # the task requeued midway (scontrol requeue, as a pre-emption does)
# The tuning: SOSMC's and ASOSMC's roll integral gains on the paper's 60 s flight, 1000
# evaluations each (fewer flights: CMA-ES asks for some points twice), about 20 s on 2 cores.
TUNE_SETS=(--set tune.budget=1000)
TUNE_REQUEUE_ROWS=100   # the tuning is requeued once SOSMC's history holds this many rows
T0=${SECONDS}

say() { echo "slurm_test: $*"; }
# The daemons' and jobs' logs, for a failure's message.
dump_logs() {
  [ -n "${W:-}" ] && [ -d "${W}" ] || return 0
  for f in "${W}"/log/*.log "${W}"/job*/logs/*.out "${W}"/tune-job/logs/*.out; do
    [ -f "${f}" ] || continue
    echo "--- ${f} (last 15 lines)"
    tail -n 15 "${f}"
  done
}

skip() {
  say "SKIP: $*"
  exit 0
}
# The message comes before the logs and again after them: CI shows only the end of the output.
fail() {
  echo "slurm_test: FAIL: $*" >&2
  dump_logs >&2
  echo "slurm_test: FAIL: $*" >&2
  exit 1
}

[ "$(id -u)" -eq 0 ] || skip "not root (it installs Slurm and runs its daemons as root)"
if pgrep -x slurmctld >/dev/null 2>&1; then
  skip "a slurmctld already runs on this machine (this test starts its own and never touches one)"
fi
case "${QUADSMC}" in /*) ;; *) QUADSMC=$(pwd)/${QUADSMC} ;; esac
[ -x "${QUADSMC}" ] || fail "no quadsmc binary at ${QUADSMC} (build it: cmake --build --preset release)"

# --- install -------------------------------------------------------------------------------------
packages=(slurmctld slurmd slurm-client munge)
if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null ||
   ! command -v sbatch >/dev/null || ! command -v munged >/dev/null; then
  say "installing ${packages[*]}"
  t=${SECONDS}
  # The packages' own services must not start: the cluster of this test is started by hand. A
  # policy-rc.d that refuses every start is Debian's way to say so during an install.
  created_policy=0
  if [ ! -e /usr/sbin/policy-rc.d ]; then
    printf '#!/bin/sh\nexit 101\n' >/usr/sbin/policy-rc.d
    chmod 755 /usr/sbin/policy-rc.d
    created_policy=1
  fi
  apt_install() {
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${packages[@]}" \
      >/tmp/quadsmc-slurm-apt.log 2>&1
  }
  apt_install || { apt-get update -qq >/dev/null 2>&1 && apt_install; } || status=$?
  [ "${created_policy}" -eq 1 ] && rm -f /usr/sbin/policy-rc.d
  [ "${status:-0}" -eq 0 ] || { cat /tmp/quadsmc-slurm-apt.log >&2; fail "apt-get install failed"; }
  rm -f /tmp/quadsmc-slurm-apt.log
  say "installed in $((SECONDS - t)) s"
fi

# --- the cluster ---------------------------------------------------------------------------------
W=$(mktemp -d /tmp/quadsmc-slurm.XXXXXX)
chmod 755 "${W}"
mkdir -p "${W}/munge" "${W}/state" "${W}/spool" "${W}/log"
chmod 755 "${W}/munge"   # munged refuses a socket folder that others may write
export SLURM_CONF=${W}/slurm.conf
pids=()   # daemons in start order: munged, slurmctld, slurmd

cleanup() {
  set +e
  if [ "${#pids[@]}" -ge 2 ]; then
    scancel --full --quiet --user=root >/dev/null 2>&1
    # slurmstepd outlives its job briefly; stopping slurmd under it leaves stray processes.
    for _ in $(seq 50); do
      [ -z "$(find "${W}/spool" -type s 2>/dev/null)" ] && break
      sleep 0.2
    done
    # ... and its process a moment after its socket (no other cluster runs here: see the skip).
    for _ in $(seq 50); do
      pgrep -x slurmstepd >/dev/null || break
      sleep 0.2
    done
  fi
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do kill -TERM "${pids[i]}" 2>/dev/null; done
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
    for _ in $(seq 50); do kill -0 "${pids[i]}" 2>/dev/null || break; sleep 0.2; done
    kill -KILL "${pids[i]}" 2>/dev/null
    wait "${pids[i]}" 2>/dev/null
  done
  rm -rf "${W}"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

node=$(slurmd -C | head -n 1)   # NodeName=<host> CPUs=... RealMemory=... as slurmd sees this node
host=$(echo "${node}" | sed -n 's/^NodeName=\([^ ]*\).*/\1/p')
cat >"${SLURM_CONF}" <<EOF
ClusterName=quadsmc-test
SlurmctldHost=${host}(127.0.0.1)
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=${W}/munge/munge.sock
CredType=cred/munge
StateSaveLocation=${W}/state
SlurmdSpoolDir=${W}/spool
SlurmctldPidFile=${W}/slurmctld.pid
SlurmdPidFile=${W}/slurmd.pid
SlurmctldLogFile=${W}/log/slurmctld.log
SlurmdLogFile=${W}/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
MailProg=/bin/true
ReturnToService=2
MinJobAge=300
${node} NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF

mungekey --create --keyfile="${W}/munge/munge.key" >/dev/null
munged -F --socket="${W}/munge/munge.sock" --key-file="${W}/munge/munge.key" \
  --pid-file="${W}/munge/munged.pid" --seed-file="${W}/munge/munged.seed" \
  --log-file="${W}/log/munged.log" >"${W}/log/munged.out" 2>&1 &
pids+=($!)
slurmctld -D -f "${SLURM_CONF}" >"${W}/log/slurmctld.out" 2>&1 &
pids+=($!)
for _ in $(seq 150); do scontrol ping 2>/dev/null | grep -q 'is UP' && break; sleep 0.2; done
scontrol ping 2>/dev/null | grep -q 'is UP' || fail "slurmctld did not come up in 30 s"
slurmd -D -f "${SLURM_CONF}" >"${W}/log/slurmd.out" 2>&1 &
pids+=($!)
for _ in $(seq 150); do [ "$(sinfo -h -o %t 2>/dev/null)" = idle ] && break; sleep 0.2; done
[ "$(sinfo -h -o %t 2>/dev/null)" = idle ] || fail "the node is not idle after 30 s: $(sinfo -h 2>&1)"
say "cluster up: ${node%% UpTime*} (in $((SECONDS - T0)) s)"

# --- helpers -------------------------------------------------------------------------------------
# The states of a job (every task of an array), sorted and unique: "COMPLETED", "PENDING RUNNING".
states() { scontrol show job "$1" -o 2>/dev/null | grep -o 'JobState=[A-Z_]*' | cut -d= -f2 | sort -u | xargs; }
field() { scontrol show job "$1" -o 2>/dev/null | grep -o "$2=[^ ]*" | head -n 1 | cut -d= -f2; }

# Waits until job $1 has ended; fails unless every task ended in state $2 (default COMPLETED).
wait_for() {
  local job=$1 want=${2:-COMPLETED} deadline=$((SECONDS + WAIT_S)) s
  while ((SECONDS < deadline)); do
    s=$(states "${job}") || s=""
    case " ${s} " in *" PENDING "* | *" RUNNING "* | *" CONFIGURING "* | *" COMPLETING "* | \
                     *" REQUEUED "* | *" REQUEUE_FED "* | *" RESIZING "* | *" SIGNALING "* | "  ") ;;
      *) [ "${s}" = "${want}" ] && return 0
         fail "job ${job} ended ${s}, expected ${want} (reason: $(field "${job}" Reason))" ;;
    esac
    if [ "$(field "${job}" Reason)" = DependencyNeverSatisfied ]; then
      fail "job ${job} waits on a dependency that can never be satisfied"
    fi
    sleep 0.5
  done
  fail "job ${job} still '$(states "${job}")' after ${WAIT_S} s"
}

# Requeues job $1 midway (scontrol requeue, as a pre-emption does) and waits until it runs again
# or has ended. Slurm holds a requeued job about two minutes before it may start again:
# StartTime=now, applied while it is pending with reason BeginTime, lifts the hold, so the test
# does not wait for it. Between the requeue and the restart the job passes through COMPLETING,
# REQUEUED and PENDING in an order that depends on the daemons' timing; the states seen are kept
# for the failure's message.
requeue_and_restart() {
  local job=$1 deadline=$((SECONDS + WAIT_S)) s reason seen=""
  scontrol requeue "${job}" || fail "scontrol requeue ${job} failed (state $(states "${job}"))"
  while ((SECONDS < deadline)); do
    s=$(states "${job}") || s="?"
    reason=$(field "${job}" Reason) || reason="?"
    [ "${seen##* }" = "${s}/${reason}" ] || seen="${seen} ${s}/${reason}"
    case "${s}" in
      RUNNING | COMPLETED)
        [ "$(field "${job}" Restarts)" = 1 ] && return 0 ;;
      PENDING)
        [ "${reason}" = BeginTime ] && { scontrol update jobid="${job}" StartTime=now 2>/dev/null || true; } ;;
      REQUEUE_HOLD)
        scontrol release "${job}" 2>/dev/null || true ;;
      COMPLETING | REQUEUED | REQUEUE_FED | CONFIGURING | SIGNALING | "") ;;
      *) fail "job ${job}, requeued, ended ${s} (reason ${reason}); states seen:${seen}" ;;
    esac
    sleep 0.1
  done
  fail "job ${job}, requeued, did not run again in ${WAIT_S} s; states seen:${seen}"
}

# Submits the sweep into folder $1 through the job writer; sets ARRAY and MERGE.
submit() {
  local out
  out=$("${QUADSMC}" --json slurm "${SCENARIO}" "$1" --shards "${SHARDS}" --max-running 2 \
        --cpus-per-task 1 --no-plot "${SETS[@]}") || fail "quadsmc slurm failed: ${out}"
  ARRAY=$(echo "${out}" | sed -n 's/.*"array_job": "\([0-9]*\)".*/\1/p')
  MERGE=$(echo "${out}" | sed -n 's/.*"merge_job": "\([0-9]*\)".*/\1/p')
  [ -n "${ARRAY}" ] && [ -n "${MERGE}" ] || fail "no job ids in the output of quadsmc slurm: ${out}"
  [ "$(field "${MERGE}" Dependency)" != "(null)" ] || fail "merge job ${MERGE} has no dependency"
}

compare() {
  for f in samples.csv summary.json; do
    [ -f "$1/merged/${f}" ] || fail "$1/merged/${f} was not written"
    cmp -s "${W}/single/${f}" "$1/merged/${f}" ||
      fail "$1/merged/${f} differs from the single-process run's ($(cmp "${W}/single/${f}" "$1/merged/${f}" 2>&1))"
  done
}

# --- the reference: one process ------------------------------------------------------------------
"${QUADSMC}" --quiet sweep "${SCENARIO}" "${SETS[@]}" --threads 2 --no-plot --out "${W}/single" \
  || fail "the single-process sweep failed"
say "single-process sweep done ($((SECONDS - T0)) s)"

# --- 1: the array and its merge ------------------------------------------------------------------
submit "${W}/job1"
grep -q -- "--array=0-$((SHARDS - 1))%2" "${W}/job1/sweep-array.sh" || fail "the array script lacks --array=0-$((SHARDS - 1))%2"
wait_for "${ARRAY}"
[ "$(scontrol show job "${ARRAY}" -o | grep -c 'JobState=COMPLETED')" -eq "${SHARDS}" ] ||
  fail "array ${ARRAY} did not run ${SHARDS} tasks"
wait_for "${MERGE}"
compare "${W}/job1"
# The job writer's estimate beside what the tasks took (each log's "... s on 1 threads").
took=$(sed -n 's/.* resumed from the journal; \([0-9.]*\) s on .*/\1/p' "${W}"/job1/logs/shard-*.out | xargs)
say "1: estimate per task: $(sed -n 's/.* per flight = \(.*\)$/\1/p' "${W}/job1/sweep-array.sh"); the tasks took ${took} s"
say "1: ${SHARDS}-task array ${ARRAY} + merge ${MERGE}: merged bytes = single process ($((SECONDS - T0)) s)"

# --- 2: one task cancelled midway, resubmitted ---------------------------------------------------
J=${W}/job2
submit "${J}"
# Waits until task $1 of the array runs with at least 10 samples in its journal (2 header lines).
midway() {
  local task=${ARRAY}_$1 journal=${J}/shard-$1/journal.csv deadline=$((SECONDS + WAIT_S))
  until [ "$(states "${task}")" = RUNNING ] && [ -f "${journal}" ] && [ "$(wc -l <"${journal}")" -ge 12 ]; do
    ((SECONDS < deadline)) || fail "task ${task} never got 10 samples into its journal"
    [ "$(states "${task}")" = COMPLETED ] && fail "task ${task} finished before it could be stopped midway"
    sleep 0.1
  done
}
task=${ARRAY}_${CANCELLED_TASK}
journal=${J}/shard-${CANCELLED_TASK}/journal.csv
midway "${CANCELLED_TASK}"
scancel "${task}"
for _ in $(seq 100); do [ "$(states "${task}")" = CANCELLED ] && break; sleep 0.1; done
[ "$(states "${task}")" = CANCELLED ] || fail "task ${task} is '$(states "${task}")' after scancel"
[ ! -f "${J}/shard-${CANCELLED_TASK}/sweep.json" ] || fail "task ${task} finished before its cancel took effect"
rows=$(($(wc -l <"${journal}") - 2))
say "2: cancelled task ${task} midway, ${rows} samples in its journal"

# Requeued midway (the task's --requeue).
midway "${REQUEUED_TASK}"
requeue_and_restart "${ARRAY}_${REQUEUED_TASK}"
say "2: requeued task ${ARRAY}_${REQUEUED_TASK} midway; it runs again"

# The merge, run by hand now, names the unfinished shard and writes nothing.
set +e
msg=$(bash "${J}/merge.sh" 2>&1)
code=$?
set -e
[ "${code}" -eq 2 ] || fail "merge.sh with a shard missing exited ${code}, expected 2: ${msg}"
echo "${msg}" | grep -q "${J}/shard-${CANCELLED_TASK} (shard ${CANCELLED_TASK}/${SHARDS} unfinished" ||
  fail "merge.sh does not name shard ${CANCELLED_TASK} and its folder: ${msg}"
[ ! -e "${J}/merged/samples.csv" ] || fail "merge.sh wrote ${J}/merged with a shard missing"

# Resubmitted: the merge then waits for it (and for the rest of the first array to end), as
# the job writer's message says: afterok on an array with a cancelled task is never satisfied.
again=$(sbatch --parsable --array="${CANCELLED_TASK}" "${J}/sweep-array.sh")
again=${again%%;*}
scontrol update jobid="${MERGE}" dependency="afterok:${again},afterany:${ARRAY}"
wait_for "${again}"
wait_for "${MERGE}"
for t in "${CANCELLED_TASK}" "${REQUEUED_TASK}"; do
  grep -Eq "[0-9]+ samples flown, [1-9][0-9]* resumed from the journal" "${J}/logs/shard-${t}.out" ||
    fail "task ${t}, cancelled or requeued midway, did not resume from its journal: $(tail -n 3 "${J}/logs/shard-${t}.out")"
done
[ "$(field "${ARRAY}_${REQUEUED_TASK}" Restarts)" = 1 ] || fail "task ${ARRAY}_${REQUEUED_TASK} was not restarted once"
compare "${J}"
say "2: resubmitted as job ${again}; both tasks resumed from their journals; merged bytes = single process"

# --- 3: a tuning as one job, requeued midway -----------------------------------------------------
TJ=${W}/tune-job
{
  cat "${ROOT}/scenarios/paper.toml"
  cat <<'EOF'

[tune]
seed = 5

[[tune.gain]]
key = "controllers.sosmc.gamma.roll"
min = 0.01
max = 10.0
scale = "log"

[[tune.gain]]
key = "controllers.asosmc.gamma.roll"
min = 0.01
max = 10.0
scale = "log"

[[tune.objective]]
metric = "whole.roll.rmse"
EOF
} >"${W}/tiny-tune.toml"
# A dry run writes the job folder and its frozen scenario copy; the reference tunes that copy
# (tuned.toml's first line names the file it was tuned from) in one process, on other threads.
"${QUADSMC}" --quiet tune "${W}/tiny-tune.toml" "${TUNE_SETS[@]}" --slurm "${TJ}" --threads 1 \
  --no-plot --dry-run || fail "quadsmc tune --slurm --dry-run failed"
grep -q -- '^#SBATCH --exclusive$' "${TJ}/tune.sh" || fail "tune.sh lacks --exclusive"
"${QUADSMC}" --quiet tune "${TJ}/scenario.toml" "${TUNE_SETS[@]}" --threads 2 --no-plot \
  --out "${W}/single-tune" || fail "the single-process tuning failed"
say "3: single-process tuning done ($((SECONDS - T0)) s)"
# Submitted into the same folder (a rerun into its own job folder is accepted).
out=$("${QUADSMC}" --json tune "${W}/tiny-tune.toml" "${TUNE_SETS[@]}" --slurm "${TJ}" --threads 1 \
      --no-plot) || fail "quadsmc tune --slurm failed: ${out}"
TUNE_JOB=$(echo "${out}" | sed -n 's/.*"job": "\([0-9]*\)".*/\1/p')
[ -n "${TUNE_JOB}" ] || fail "no job id in the output of quadsmc tune --slurm: ${out}"
history=${TJ}/tune/sosmc/history.csv
deadline=$((SECONDS + WAIT_S))
until [ "$(states "${TUNE_JOB}")" = RUNNING ] && [ -f "${history}" ] &&
      [ "$(wc -l <"${history}")" -gt "${TUNE_REQUEUE_ROWS}" ]; do
  ((SECONDS < deadline)) || fail "tune job ${TUNE_JOB} never got ${TUNE_REQUEUE_ROWS} rows into ${history}"
  [ "$(states "${TUNE_JOB}")" = COMPLETED ] && fail "tune job ${TUNE_JOB} finished before it could be requeued midway"
  sleep 0.1
done
rows=$(($(wc -l <"${history}") - 1))
requeue_and_restart "${TUNE_JOB}"
say "3: requeued tune job ${TUNE_JOB} midway, ${rows} rows in SOSMC's history; it runs again"
wait_for "${TUNE_JOB}"
[ "$(field "${TUNE_JOB}" Restarts)" = 1 ] || fail "tune job ${TUNE_JOB} was not restarted once"
grep -Eq "sosmc \(.*evaluations \([1-9][0-9]* resumed\)" "${TJ}/logs/tune.out" ||
  fail "tune job ${TUNE_JOB}, requeued midway, did not resume from its history: $(tail -n 5 "${TJ}/logs/tune.out")"
histories=$(cd "${W}/single-tune" && find . -name history.csv | sort | xargs)
[ "$(cd "${TJ}/tune" && find . -name history.csv | sort | xargs)" = "${histories}" ] ||
  fail "the job wrote other histories than the single process (${histories})"
for f in tuned.toml tune.json ${histories}; do
  [ -f "${TJ}/tune/${f}" ] || fail "${TJ}/tune/${f} was not written"
  cmp -s "${W}/single-tune/${f}" "${TJ}/tune/${f}" ||
    fail "${TJ}/tune/${f} differs from the single-process tuning's ($(cmp "${W}/single-tune/${f}" "${TJ}/tune/${f}" 2>&1))"
done
say "3: estimate: $(sed -n 's/.* per flight = \(.*\)$/\1/p' "${TJ}/tune.sh"); tuned.toml, tune.json, ${histories}: bytes = single process ($((SECONDS - T0)) s)"
say "PASS in $((SECONDS - T0)) s"
