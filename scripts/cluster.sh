#!/usr/bin/env bash
# cluster.sh up|down|status: a one-node Slurm cluster on this machine for sweeps
# (scripts/rhizodem cluster ...). `up` starts munged (as user munge), slurmctld and
# slurmd for one node on 127.0.0.1 with CPUs = nproc and RealMemory from /proc/meminfo,
# config and state under $RHIZODEM_SLURM_DIR (default /tmp/rhizodem-slurm), waits until
# the node is idle and prints the `export SLURM_CONF=...` line. The munged is the
# cluster's own, on a socket in the state dir (AuthInfo=socket=...), so clusters of
# several users or tests on one machine neither share nor stop each other's. `down` stops the
# daemons it started; `status` shows sinfo and squeue, or says the cluster is down
# (exit 1). Both are idempotent. Ports: $RHIZODEM_SLURM_PORT (slurmctld, default 6817)
# and the next one (slurmd). Needs root (the daemons and munged's key).
set -euo pipefail
export PATH="/usr/bin:/usr/sbin:/bin:/sbin:$PATH"

S="${RHIZODEM_SLURM_DIR:-/tmp/rhizodem-slurm}"
CONF="$S/slurm.conf"
PORT="${RHIZODEM_SLURM_PORT:-6817}"
NODE=rhizodem1
KEY=/etc/munge/munge.key
# munged runs as user munge, which may not enter $S (a private temporary dir): its socket,
# pid, seed and log go to a dir of its own under /run, named after the state dir.
MUNGE_DIR="/run/rhizodem-munge/$(realpath -m "$S" | md5sum | cut -c1-16)"
SOCKET="$MUNGE_DIR/munge.socket"
export SLURM_CONF="$CONF"

say() { echo "[cluster] $*"; }
die() { echo "[cluster] error: $*" >&2; exit 1; }

alive() { [[ -f "$1" ]] && kill -0 "$(cat "$1")" 2>/dev/null; }

need_root() {
  [[ "$(id -u)" -eq 0 ]] || die "needs root (slurmctld, slurmd and munged run as system users; run it as root)"
  local t
  for t in munged munge slurmctld slurmd sinfo squeue; do
    command -v "$t" >/dev/null || die "'$t' not found: install the Debian packages slurm-wlm and munge"
  done
}

munge_ok() { munge -n --socket="$SOCKET" </dev/null 2>/dev/null | unmunge --socket="$SOCKET" >/dev/null 2>&1; }

start_munge() {
  if alive "$MUNGE_DIR/munged.pid" && munge_ok; then
    return 0  # ours answers already
  fi
  if [[ ! -s "$KEY" ]]; then
    say "creating the munge key $KEY"
    mkdir -p /etc/munge
    mungekey -c -k "$KEY" 2>/dev/null || dd if=/dev/urandom of="$KEY" bs=1 count=1024 status=none
  fi
  chown munge:munge /etc/munge "$KEY"
  chmod 700 /etc/munge
  chmod 400 "$KEY"
  mkdir -p "$MUNGE_DIR"
  chmod 755 /run/rhizodem-munge
  chown munge:munge "$MUNGE_DIR"
  chmod 755 "$MUNGE_DIR"
  rm -f "$SOCKET" "$SOCKET.lock"
  runuser -u munge -- munged --socket="$SOCKET" --pid-file="$MUNGE_DIR/munged.pid" \
    --seed-file="$MUNGE_DIR/munged.seed" --log-file="$MUNGE_DIR/munged.log" --key-file="$KEY" ||
    die "munged did not start (see $MUNGE_DIR/munged.log)"
  local i
  for i in $(seq 1 50); do
    munge_ok && return 0
    sleep 0.1
  done
  die "munged runs but munge/unmunge fail on $SOCKET (see $MUNGE_DIR/munged.log)"
}

write_conf() {
  local cpus mem host
  cpus="$(nproc)"
  mem=$(( $(awk '/^MemTotal:/ {print $2}' /proc/meminfo) / 1024 * 9 / 10 ))  # MB, a margin kept
  host="$(hostname -s)"
  mkdir -p "$S/state" "$S/spool"
  cat >"$CONF.tmp" <<EOF
# One-node Slurm cluster of rhizodem (scripts/cluster.sh); state under $S.
ClusterName=rhizodem
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$PORT
SlurmdPort=$(( PORT + 1 ))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$SOCKET
StateSaveLocation=$S/state
SlurmdSpoolDir=$S/spool
SlurmctldPidFile=$S/slurmctld.pid
SlurmdPidFile=$S/slurmd.pid
SlurmctldLogFile=$S/slurmctld.log
SlurmdLogFile=$S/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
SchedulerParameters=batch_sched_delay=0
ReturnToService=2
MpiDefault=none
MinJobAge=60
NodeName=$NODE NodeHostname=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=main Nodes=$NODE Default=YES MaxTime=INFINITE State=UP
EOF
  mv "$CONF.tmp" "$CONF"
}

node_state() { sinfo -h -n "$NODE" -o %T 2>/dev/null | head -n 1; }

do_up() {
  need_root
  mkdir -p "$S"
  if alive "$S/slurmctld.pid" && alive "$S/slurmd.pid" && alive "$MUNGE_DIR/munged.pid" && [[ "$(node_state)" == idle* || "$(node_state)" == mixed* || "$(node_state)" == alloc* ]]; then
    say "already up ($NODE: $(node_state))"
    echo "export SLURM_CONF=$CONF"
    return 0
  fi
  start_munge
  alive "$S/slurmctld.pid" || write_conf
  if ! alive "$S/slurmctld.pid"; then
    slurmctld -i -c || die "slurmctld did not start (see $S/slurmctld.log)"
  fi
  if ! alive "$S/slurmd.pid"; then
    slurmd -N "$NODE" || die "slurmd did not start (see $S/slurmd.log)"
  fi
  local i st=""
  for i in $(seq 1 120); do
    st="$(node_state)"
    [[ "$st" == idle* ]] && break
    if [[ "$st" == drain* || "$st" == down* ]] && (( i > 20 )); then
      scontrol update nodename="$NODE" state=resume 2>/dev/null || true
    fi
    sleep 0.5
  done
  [[ "$st" == idle* ]] || die "node $NODE is '${st:-unknown}' after 60 s, not idle: $(sinfo -h -R 2>/dev/null | head -n 1) (logs: $S/slurmctld.log, $S/slurmd.log)"
  say "up: node $NODE idle, $(nproc) CPUs (config $CONF)"
  echo "export SLURM_CONF=$CONF"
}

stop_pid() {  # pid file, name
  alive "$1" || { rm -f "$1"; return 0; }
  local pid i
  pid="$(cat "$1")"
  kill -TERM "$pid" 2>/dev/null || true
  for i in $(seq 1 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  kill -0 "$pid" 2>/dev/null && kill -KILL "$pid" 2>/dev/null || true
  rm -f "$1"
  say "stopped $2 (pid $pid)"
}

do_down() {
  need_root
  if alive "$S/slurmctld.pid"; then
    scancel --quiet --partition=main 2>/dev/null || true
  fi
  stop_pid "$S/slurmd.pid" slurmd
  stop_pid "$S/slurmctld.pid" slurmctld
  stop_pid "$MUNGE_DIR/munged.pid" munged
  rm -rf "$MUNGE_DIR"
  say "down"
}

do_status() {
  if ! alive "$S/slurmctld.pid"; then
    say "down (no slurmctld of ours; state dir $S)"
    return 1
  fi
  say "up (SLURM_CONF=$CONF)"
  sinfo || true
  squeue || true
}

case "${1:-}" in
  up) do_up ;;
  down) do_down ;;
  status) do_status ;;
  *) echo "usage: cluster.sh up|down|status (one-node Slurm; state dir \$RHIZODEM_SLURM_DIR, default /tmp/rhizodem-slurm)" >&2
     exit 2 ;;
esac
