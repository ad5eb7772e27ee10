#!/usr/bin/env bash
# The SLURM profile on a real SLURM cluster (issue 13), called by .ci/run.
#
# As root on Debian: installs SLURM and munge with apt-get, writes a one-node cluster on
# 127.0.0.1 (no accounting database, the node's real CPUs and memory), starts munged,
# slurmctld and slurmd in the foreground as background processes, and then
#   1. runs the quick workflow locally and through SLURM side by side
#      (benchmarks/bench_slurm.py: both times, their ratio, outputs compared byte for
#      byte) with the shipped profile: --profile workflow/profiles/slurm. With
#      --local-results DIR (what .ci/run passes: the results/ that .ci/workflow.sh just
#      made locally) only the SLURM run happens, compared with DIR;
#   2. checks that the jobs went through SLURM (the job ids in Snakemake's log, every
#      one COMPLETED), and the results against the reference (shcsnake report-diff);
#   3. checks the bad cases: a partition that does not exist, and a rule that asks for
#      more CPUs or memory than the node has, fail at once naming rule and resource.
# The daemons it started are always stopped by pid (trap), the cluster's files removed.
# Exits non-zero on any failure. Outside CI it skips (exit 0, with a message) without
# root or apt-get, or when apt-get cannot install the packages (no mirror reachable);
# under CI=true each of those is a failure (issue 28 §3: a skipped check must not pass),
# except on a machine that demonstrably has no package manager at all, which it says.
# With --install-only it stops after installing the packages (what .ci/run does in the
# background while the venv is built: apt's download and dpkg are I/O, not CPU).
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
local_results=
install_only=0
if [ "${1:-}" = --local-results ]; then
  local_results=${2:?--local-results needs a directory}
elif [ "${1:-}" = --install-only ]; then
  install_only=1
fi

fail() {
  echo "slurm.sh: FAILED, $*" >&2
  exit 1
}
skip() {
  [ "${CI:-}" = true ] && fail "$* (CI=true: a skipped SLURM check is a failure)"
  echo "slurm.sh: SKIPPED, $*"
  exit 0
}
MANAGERS="apt-get dnf yum zypper apk pacman"
found_manager=
for m in $MANAGERS; do command -v "$m" >/dev/null 2>&1 && found_manager="$found_manager $m"; done
if [ -z "$found_manager" ]; then
  echo "slurm.sh: NOT POSSIBLE here: this machine has no package manager (none of" \
    "$MANAGERS on PATH), so SLURM cannot be installed; the profile's dry-run tests" \
    "(tests/test_slurm_profile.py) are the check on such a machine"
  exit 0
fi
[ "$(id -u)" = 0 ] || skip "needs root (it installs and starts SLURM)"
command -v apt-get >/dev/null 2>&1 || skip "needs apt-get (Debian or Ubuntu); found:$found_manager"

# one test cluster per machine at a time; never take over a SLURM we did not write
mkdir -p /run/lock
exec 9>/run/lock/shcsnake-slurm.lock
flock -w 1800 9 || fail "another .ci/slurm.sh holds /run/lock/shcsnake-slurm.lock"
CONF=/etc/slurm/slurm.conf
MARK="# written by shcsnake .ci/slurm.sh"
if [ -e "$CONF" ] && ! grep -qxF "$MARK" "$CONF"; then
  fail "$CONF exists and was not written by this script; not touching a real cluster"
fi
for daemon in slurmctld slurmd; do
  if pid=$(pgrep -x "$daemon"); then
    fail "$daemon is already running (pid $pid); stop it first"
  fi
done

echo "== slurm: install slurmctld slurmd slurm-client munge"
export DEBIAN_FRONTEND=noninteractive
APT=(apt-get -o DPkg::Lock::Timeout=300 -y -qq)
PKGS=(slurmctld slurmd slurm-client munge)
installed=$(dpkg-query -W -f='${Status}\n' "${PKGS[@]}" 2>/dev/null | grep -c "ok installed" || true)
if [ "$installed" = "${#PKGS[@]}" ]; then
  echo "already installed"
else
  # package lists: fetched if there are none, refetched if they are stale
  apt-cache show slurmctld >/dev/null 2>&1 || "${APT[@]}" update
  "${APT[@]}" install --no-install-recommends "${PKGS[@]}" >/dev/null \
    || { "${APT[@]}" update && "${APT[@]}" install --no-install-recommends "${PKGS[@]}" >/dev/null; } \
    || skip "apt-get could not install ${PKGS[*]} (no package mirror reachable?)"
fi
slurmctld -V
if [ "$install_only" = 1 ]; then
  echo "== slurm: installed in $(( $(date +%s) - start )) s"
  exit 0
fi

# the cluster's state, logs and the runs' working directories
STATE=$(mktemp -d /tmp/shcsnake-slurm.XXXXXX)
PIDS=()
wrote_conf=0
cleanup() {
  rc=$?
  set +e
  if [ "${#PIDS[@]}" -gt 0 ]; then
    # cancel whatever is left (only our jobs: this cluster is ours), then stop daemons
    mapfile -t jobs_left < <(squeue --noheader --format=%i 2>/dev/null)
    [ "${#jobs_left[@]}" = 0 ] || scancel "${jobs_left[@]}" 2>/dev/null
    for pid in "${PIDS[@]}"; do kill "$pid" 2>/dev/null; done
    for _ in $(seq 50); do
      alive=0
      for pid in "${PIDS[@]}"; do kill -0 "$pid" 2>/dev/null && alive=1; done
      [ "$alive" = 0 ] && break
      sleep 0.2
    done
    for pid in "${PIDS[@]}"; do kill -9 "$pid" 2>/dev/null; done
    wait 2>/dev/null
  fi
  [ "$wrote_conf" = 1 ] && rm -f "$CONF"
  if [ "$rc" = 0 ]; then
    rm -rf "$STATE"
  else
    echo "slurm.sh: logs kept in $STATE" >&2
    tail -n 20 "$STATE"/*.log 2>/dev/null >&2
  fi
  echo "== slurm: done in $(( $(date +%s) - start )) s (exit $rc)"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

echo "== slurm: one-node cluster on 127.0.0.1"
# munge: the key (if the package made none), and a socket directory others can enter
if [ ! -s /etc/munge/munge.key ]; then
  install -d -o munge -g munge -m 0700 /etc/munge
  dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
  chown munge:munge /etc/munge/munge.key
  chmod 0400 /etc/munge/munge.key
fi
install -d -o munge -g munge -m 0755 /run/munge
install -d -o munge -g munge -m 0700 /var/lib/munge /var/log/munge
setpriv --reuid=munge --regid=munge --init-groups munged --foreground \
  >"$STATE/munged.log" 2>&1 &
PIDS+=($!)
for _ in $(seq 50); do munge -n >/dev/null 2>&1 && break; sleep 0.2; done
munge -n | unmunge >/dev/null || fail "munged does not answer"

host=$(hostname -s)
node=$(slurmd -C | head -n 1)   # NodeName=... CPUs=... RealMemory=... (this machine)
mkdir -p /etc/slurm "$STATE/slurmctld" "$STATE/slurmd"
cat >"$CONF" <<EOF
$MARK
# A one-node test cluster on 127.0.0.1 without accounting; removed when the script ends.
ClusterName=shcsnake-ci
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
ReturnToService=2
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
# finished jobs stay visible to squeue for an hour (there is no sacct to ask)
MinJobAge=3600
StateSaveLocation=$STATE/slurmctld
SlurmdSpoolDir=$STATE/slurmd
SlurmctldPidFile=$STATE/slurmctld.pid
SlurmdPidFile=$STATE/slurmd.pid
SlurmctldLogFile=$STATE/slurmctld.log
SlurmdLogFile=$STATE/slurmd.log
$node NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
wrote_conf=1
echo "$node"
slurmctld -D >"$STATE/slurmctld.out" 2>&1 &
PIDS+=($!)
slurmd -D >"$STATE/slurmd.out" 2>&1 &
PIDS+=($!)
for _ in $(seq 120); do
  [ "$(sinfo --noheader --format=%T 2>/dev/null)" = idle ] && break
  sleep 0.5
done
sinfo
[ "$(sinfo --noheader --format=%T)" = idle ] || fail "the node did not come up idle"

[ -x .venv/bin/python ] || sh tools/bootstrap.sh
REPO=$(pwd)
PY=$REPO/.venv/bin/python
export MPLBACKEND=Agg

BENCH="$STATE/bench"
if [ -n "$local_results" ] && [ -d "$local_results" ]; then
  echo "== slurm: the quick workflow through SLURM, compared with $local_results (local)"
  bench_args=(--against "$local_results")
else
  echo "== slurm: the quick workflow, local (--cores 2) and through SLURM, side by side"
  bench_args=()
fi
timeout -k 30 2400 "$PY" "$REPO/benchmarks/bench_slurm.py" --keep "$BENCH" "${bench_args[@]}" \
  || fail "bench_slurm.py (a run failed or the outputs differ)"
RUN="$BENCH/slurm-0"

echo "== slurm: the jobs went through SLURM"
mapfile -t ids < <(grep -o 'submitted with SLURM jobid [0-9]*' "$RUN/snakemake.out" | awk '{print $NF}')
[ "${#ids[@]}" -ge 2 ] || fail "expected at least 2 SLURM jobs in Snakemake's log, found ${#ids[@]}"
states=$(squeue --noheader --states=all --jobs="$(IFS=,; echo "${ids[*]}")" --format='%i %T')
echo "$states"
[ "$(grep -c ' COMPLETED$' <<<"$states")" = "${#ids[@]}" ] \
  || fail "not every SLURM job of the run is COMPLETED"

echo "== slurm: results against the reference"
"$REPO/.venv/bin/shcsnake" report-diff reports/reference "$RUN/results" \
  || fail "report-diff: the SLURM run's results differ from reports/reference"

echo "== slurm: bad cases fail at once, naming the rule and the resource"
bad_case() {  # bad_case NAME EXPECTED-TEXT SNAKEMAKE-ARGS...
  local name=$1 expected=$2 dir="$STATE/bad-$1" t0 rc
  shift 2
  mkdir -p "$dir"
  t0=$(date +%s)
  set +e
  (cd "$dir" && timeout -k 10 180 "$PY" -m snakemake results/channels/uneven.parquet \
    --snakefile "$REPO/Snakefile" --directory "$dir" --configfile "$REPO/config/quick.yaml" \
    --profile "$REPO/workflow/profiles/slurm" "$@") \
    >"$dir/snakemake.out" 2>&1
  rc=$?
  set -e
  local took=$(( $(date +%s) - t0 ))
  if [ "$rc" = 0 ] || [ "$rc" = 124 ] || [ "$rc" = 137 ] || [ "$took" -gt 90 ]; then
    tail -n 30 "$dir/snakemake.out" >&2
    fail "bad case '$name': exit $rc after $took s (expected a quick failure)"
  fi
  grep -F -- "$expected" "$dir/snakemake.out" | grep -F generate_channels | head -n 1 \
    || fail "bad case '$name': no message naming generate_channels and '$expected'"
  echo "bad case '$name': failed in $took s as it should"
}
bad_case partition "partition 'nosuchpartition' does not exist" \
  --default-resources slurm_partition=nosuchpartition
bad_case cpus "asks for 64 CPUs" --set-resources generate_channels:cpus_per_task=64
bad_case memory "asks for 100000000 MB" --set-resources generate_channels:mem_mb=100000000
pending=$(squeue --noheader --states=PENDING --format=%i)
[ -z "$pending" ] || fail "jobs left PENDING: $pending"
