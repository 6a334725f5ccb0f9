#!/usr/bin/env bash
# tests/batch/run_recipes.sh SOURCE BUILD: runs the README's Slurm and GNU
# parallel recipes exactly as written, on this machine, and checks that each
# merged results.csv equals the unsharded sweep's.
#
# Slurm: munged, slurmctld and slurmd as a one-node cluster on localhost,
# everything (config, state, spool, logs, the munge key and socket, free
# ports) in a folder of its own, so that it touches no system configuration
# and several checkouts can run it at once; stopped on exit.
# GNU parallel: the recipe with HOSTS=: (":" is this machine).
# Debian's slurm-wlm, munge and parallel are installed when missing (as root
# or with password-less sudo); without them the test is skipped (exit 77).
set -euo pipefail
SOURCE="$(cd "$1" && pwd)"
BUILD="$(cd "$2" && pwd)"
WORK="$BUILD/test_tmp/batch"
PACKAGES=(slurm-wlm munge parallel)

skip() {
  echo "SKIPPED: $*"
  exit 77
}

install_missing() {
  local tool missing=0
  for tool in slurmctld slurmd sbatch sinfo munged parallel; do
    command -v "$tool" >/dev/null || missing=1
  done
  [ "$missing" -eq 0 ] && return 0
  local sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    sudo -n true 2>/dev/null || skip "slurm-wlm, munge or parallel missing and no root to install them (apt-get install ${PACKAGES[*]})"
    sudo="sudo -n"
  fi
  echo "installing ${PACKAGES[*]}"
  { $sudo apt-get update -qq && DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq \
      --no-install-recommends "${PACKAGES[@]}"; } >"$WORK/apt.log" 2>&1 ||
    skip "apt-get install ${PACKAGES[*]} failed (no network or repository?): $(tail -n 3 "$WORK/apt.log")"
}

# The README block marked `(batch recipe: NAME)`, verbatim.
recipe() {
  /usr/bin/python3 - "$SOURCE/README.md" "$1" <<'EOF'
import sys
lines = open(sys.argv[1]).read().split("\n")
marker = f"(batch recipe: {sys.argv[2]};"
at = next(i for i, l in enumerate(lines) if marker in l)
start = next(i for i in range(at, len(lines)) if lines[i].startswith("```sh")) + 1
end = next(i for i in range(start, len(lines)) if lines[i].strip() == "```")
print("\n".join(lines[start:end]))
EOF
}

# A folder standing in for the repository root (the recipes use build/ and assets/).
repo_folder() {
  mkdir -p "$1"
  ln -sfn "$SOURCE/assets" "$1/assets"
  ln -sfn "$BUILD" "$1/build"
}

# results.csv without the columns that differ between two runs of one case.
comparable() {
  /usr/bin/python3 - "$1" <<'EOF'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
for row in rows:
    for column in ("wall_s", "controller_us_median", "controller_us_p99", "result_path"):
        row[column] = ""
    print(",".join(row.values()))
EOF
}

expect_same_as_unsharded() {
  local merged="$1" what="$2"
  [ -s "$merged" ] || { echo "FAIL: $what: no merged results.csv at $merged"; exit 1; }
  if ! diff <(comparable "$WORK/unsharded/sweep/results.csv") <(comparable "$merged"); then
    echo "FAIL: $what: the merged results.csv differs from the unsharded sweep's"
    exit 1
  fi
  echo "ok: $what: merged results.csv ($(($(wc -l <"$merged") - 1)) cases) equals the unsharded sweep's"
}

free_port() {
  /usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

STARTED=()  # the PIDs of the daemons this script started, stopped on exit
stop_cluster() {
  local pid
  for pid in "${STARTED[@]}"; do kill "$pid" 2>/dev/null || true; done
  [ -f "$WORK/slurm/munged.pid" ] && kill "$(cat "$WORK/slurm/munged.pid")" 2>/dev/null || true
  for pid in "${STARTED[@]}"; do wait "$pid" 2>/dev/null || true; done
}

start_cluster() {
  local dir="$WORK/slurm" node
  node="$(hostname -s)"
  mkdir -p "$dir/state" "$dir/spool"
  chmod 755 "$dir"  # munged wants its socket's folder not writable by others
  head -c 1024 /dev/urandom >"$dir/munge.key"
  chmod 400 "$dir/munge.key"
  munged --force --key-file="$dir/munge.key" --socket="$dir/munge.sock" --pid-file="$dir/munged.pid" \
    --log-file="$dir/munged.log" --seed-file="$dir/munged.seed" ||
    { cat "$dir/munged.log"; echo "FAIL: munged did not start"; exit 1; }
  cat >"$dir/slurm.conf" <<EOF
ClusterName=vsnettest
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$(free_port)
SlurmdPort=$(free_port)
AuthType=auth/munge
AuthInfo=socket=$dir/munge.sock
CredType=cred/munge
SlurmUser=$(id -un)
SlurmdUser=$(id -un)
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MailProg=/bin/true
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=local Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
  export SLURM_CONF="$dir/slurm.conf"
  slurmctld -D >"$dir/slurmctld.out" 2>&1 &
  STARTED+=($!)
  slurmd -D -N "$node" >"$dir/slurmd.out" 2>&1 &
  STARTED+=($!)
  local i
  for i in $(seq 60); do
    sinfo -h -o %t 2>/dev/null | grep -q '^idle' && { echo "ok: one-node Slurm cluster up ($node)"; return 0; }
    sleep 0.5
  done
  tail -n 20 "$dir/slurmctld.log" "$dir/slurmd.log" "$dir/slurmctld.out" "$dir/slurmd.out" || true
  echo "FAIL: the Slurm cluster did not come up within 30 s"
  exit 1
}

rm -rf "$WORK"
mkdir -p "$WORK"
install_missing
trap stop_cluster EXIT

# the unsharded sweep, the oracle
repo_folder "$WORK/unsharded"
(cd "$WORK/unsharded" && build/vsnet compare assets/scenarios/thesis/*.yaml --out sweep >/dev/null)

start_cluster
repo_folder "$WORK/slurm_run"
(cd "$WORK/slurm_run" && bash -euo pipefail -c "$(recipe slurm)") ||
  { tail -n 20 "$WORK"/slurm_run/sweep/slurm-*.out "$WORK/slurm/slurmctld.log" || true; echo "FAIL: the Slurm recipe"; exit 1; }
expect_same_as_unsharded "$WORK/slurm_run/sweep/all/results.csv" "Slurm job array"

repo_folder "$WORK/parallel_run"
(cd "$WORK/parallel_run" && HOSTS=: bash -euo pipefail -c "$(recipe parallel)") ||
  { echo "FAIL: the GNU parallel recipe"; exit 1; }
expect_same_as_unsharded "$WORK/parallel_run/sweep/all/results.csv" "GNU parallel"
