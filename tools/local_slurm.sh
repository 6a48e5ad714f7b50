#!/usr/bin/env bash
# A real single-node SLURM on this machine, for the cluster test of the workflow.
#
#   tools/local_slurm.sh start   # install (apt) if missing, configure, start, wait for "idle"
#   tools/local_slurm.sh stop    # stop the daemons by their PIDs; nothing left running
#   tools/local_slurm.sh status
#
# Needs root. Safe to run twice (a running daemon is left as it is). One node named
# `localhost` (slurmd -N localhost, whatever the host name), with the machine's CPUs and a
# little less than its memory; no cgroups, no accounting (the workflow profile asks the
# plugin to use squeue); EnforcePartLimits=ALL, so a job asking for more than the node has
# is refused at once instead of pending forever. Partition `local`.
set -euo pipefail

CONF_DIR=/etc/slurm
STATE=/var/lib/springlegs-slurm
CTLD_PID=/run/slurmctld.pid
SLURMD_PID=/run/slurmd.pid
MUNGE_PID=/run/munge/munged.pid

log() { echo "local_slurm: $*" >&2; }

alive() { [ -f "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null; }

install_packages() {
  local missing=()
  for exe in slurmctld slurmd sinfo munged; do
    command -v "$exe" >/dev/null || missing+=("$exe")
  done
  [ ${#missing[@]} -eq 0 ] && return
  log "installing slurmctld slurmd slurm-client munge (missing: ${missing[*]})"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
    slurmctld slurmd slurm-client munge >/dev/null
}

write_conf() {
  local cpus mem_mb
  cpus=$(nproc)
  mem_mb=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 - 1024 ))  # 1 GiB spare
  mkdir -p "$CONF_DIR" "$STATE/ctld" "$STATE/d" "$STATE/log"
  chown -R slurm:slurm "$STATE"
  cat >"$CONF_DIR/slurm.conf" <<EOF
# written by springlegs tools/local_slurm.sh
ClusterName=springlegs
SlurmctldHost=localhost
SlurmUser=slurm
AuthType=auth/munge
StateSaveLocation=$STATE/ctld
SlurmdSpoolDir=$STATE/d
SlurmctldPidFile=$CTLD_PID
SlurmdPidFile=$SLURMD_PID
SlurmctldLogFile=$STATE/log/slurmctld.log
SlurmdLogFile=$STATE/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
ReturnToService=2
MinJobAge=300
EnforcePartLimits=ALL
SchedulerType=sched/backfill
NodeName=localhost CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=local Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
}

start_munge() {
  alive "$MUNGE_PID" && return
  mkdir -p /run/munge /var/log/munge /var/lib/munge
  chown munge:munge /run/munge /var/log/munge /var/lib/munge
  chmod 0755 /run/munge
  if [ ! -s /etc/munge/munge.key ]; then
    log "creating the munge key"
    mungekey --create --keyfile=/etc/munge/munge.key 2>/dev/null \
      || dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
    chown munge:munge /etc/munge/munge.key
    chmod 0400 /etc/munge/munge.key
  fi
  runuser -u munge -- /usr/sbin/munged --pid-file="$MUNGE_PID"
}

wait_idle() {
  local state=""
  for _ in $(seq 1 120); do
    state=$(sinfo -h -o %t 2>/dev/null | head -n 1 || true)
    if [ "$state" = "idle" ]; then
      log "node localhost is idle"
      return 0
    fi
    sleep 0.5
  done
  log "node not idle after 60 s (state: '${state:-none}'); see $STATE/log"
  return 1
}

start() {
  install_packages
  write_conf
  start_munge
  # a pid file left behind by a daemon that died would make the next start or a package
  # removal fail: remove stale ones
  for f in "$CTLD_PID" "$SLURMD_PID"; do
    if [ -f "$f" ] && ! alive "$f"; then rm -f "$f"; fi
  done
  alive "$CTLD_PID" || slurmctld
  alive "$SLURMD_PID" || slurmd -N localhost
  wait_idle
}

stop_one() {
  local name=$1 pidfile=$2 pid
  if alive "$pidfile"; then
    pid=$(cat "$pidfile")
    kill "$pid"
    for _ in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -0 "$pid" 2>/dev/null && kill -9 "$pid"
    log "stopped $name ($pid)"
  fi
  rm -f "$pidfile"
}

stop() {
  # jobs first, so that no step is left running on the node
  command -v scancel >/dev/null && alive "$CTLD_PID" && scancel --full --quiet -u root || true
  stop_one slurmd "$SLURMD_PID"
  stop_one slurmctld "$CTLD_PID"
  stop_one munged "$MUNGE_PID"
}

status() {
  for pair in "slurmctld:$CTLD_PID" "slurmd:$SLURMD_PID" "munged:$MUNGE_PID"; do
    if alive "${pair#*:}"; then echo "${pair%%:*} running"; else echo "${pair%%:*} stopped"; fi
  done
  command -v sinfo >/dev/null && alive "$CTLD_PID" && sinfo || true
}

[ "$(id -u)" -eq 0 ] || { log "needs root"; exit 2; }
case "${1:-}" in
  start) start ;;
  stop) stop ;;
  status) status ;;
  *) echo "usage: $0 start|stop|status" >&2; exit 2 ;;
esac
