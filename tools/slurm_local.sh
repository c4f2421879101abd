#!/usr/bin/env bash
# A real one-node SLURM cluster on this machine, for tests and for trying a sweep by hand:
#   sudo bash tools/slurm_local.sh up      # install Debian's slurm-wlm + munge if missing, start, wait
#   bash tools/slurm_local.sh status       # the partition's state (exit 0 when the node is up)
#   sudo bash tools/slurm_local.sh down    # stop the daemons
# Then: fishrl-train -m experiment=debug seed=0,1 hydra/launcher=submitit_slurm hydra.launcher.partition=local
# One partition `local` with this machine's cores and memory, no accounting (slurmdbd is not
# needed: submitit falls back to squeue), process tracking without cgroups (a container has none).
set -euo pipefail
state=/tmp/fishrl-slurm
conf=/etc/slurm/slurm.conf

install() {
  command -v slurmctld >/dev/null && command -v munged >/dev/null && return
  [ "$(id -u)" = 0 ] || { echo "slurm_local: installing slurm-wlm needs root" >&2; exit 3; }
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q slurm-wlm munge >"$state/apt.log" 2>&1 || {
    echo "slurm_local: apt-get install slurm-wlm munge failed (see $state/apt.log)" >&2; exit 3; }
}

write_conf() {
  local host cpus mem
  host=$(hostname -s)
  cpus=$(nproc)
  mem=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 - 1024 ))  # MB, 1 GB left to the system
  mkdir -p /etc/slurm "$state/spool" "$state/ctld"
  cat >"$conf" <<EOF
ClusterName=fishrl
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
ReturnToService=2
SlurmdSpoolDir=$state/spool
StateSaveLocation=$state/ctld
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
SlurmctldLogFile=$state/slurmctld.log
SlurmdLogFile=$state/slurmd.log
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
KillWait=30
NodeName=$host CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
}

up() {
  mkdir -p "$state"
  if status >/dev/null; then echo "slurm_local: partition local is up"; return; fi
  [ "$(id -u)" = 0 ] || { echo "slurm_local: starting a cluster needs root" >&2; exit 3; }
  install
  write_conf
  if ! pgrep -x munged >/dev/null; then
    mkdir -p /etc/munge /run/munge /var/log/munge /var/lib/munge
    [ -s /etc/munge/munge.key ] || { dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 2>/dev/null; }
    chown -R munge:munge /etc/munge /run/munge /var/log/munge /var/lib/munge 2>/dev/null || true
    chmod 400 /etc/munge/munge.key
    su -s /bin/sh munge -c "munged" 2>/dev/null 9>&- || munged --force 9>&-
  fi
  # the daemons do not inherit the lock's descriptor (9): one that held it would block every later `up`
  pgrep -x slurmctld >/dev/null || slurmctld -c 9>&-  # a cold start: no job of an earlier cluster comes back
  pgrep -x slurmd >/dev/null || slurmd 9>&-
  for _ in $(seq 60); do
    if sinfo -h -o %t 2>/dev/null | grep -qE '^(idle|mix|alloc)'; then
      echo "slurm_local: partition local is up ($(nproc) CPUs)"
      return
    fi
    scontrol update nodename="$(hostname -s)" state=resume >/dev/null 2>&1 || true
    sleep 1
  done
  echo "slurm_local: the node did not come up; logs in $state" >&2
  exit 4
}

down() {
  scancel --user "$(id -un)" 2>/dev/null || true  # this cluster's jobs end with it
  pkill -x slurmd || true
  pkill -x slurmctld || true
}

status() {
  sinfo -h -o "%P %t %c" 2>/dev/null | grep -qE ' (idle|mix|alloc) ' && sinfo -h -o "%P %t %c"
}

case "${1:-}" in
  up) mkdir -p "$state"; exec 9>"$state/up.lock"; flock 9; up ;;  # concurrent ups (test workers) wait in turn
  down) down ;;
  status) status ;;
  *) echo "usage: slurm_local.sh up|down|status" >&2; exit 2 ;;
esac
