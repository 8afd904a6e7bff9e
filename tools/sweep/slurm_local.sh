#!/usr/bin/env bash
# slurm_local.sh: a one-node Slurm cluster on this machine for testing sweeps (as root; no systemd
# needed): writes its own slurm.conf and munge key into a state folder and starts munged,
# slurmctld and slurmd there directly; nothing under /etc is touched.
#
#   tools/sweep/slurm_local.sh start [STATE]   start (default STATE: build/host/slurm-local);
#                                              prints the line to eval for the client commands
#   tools/sweep/slurm_local.sh stop [STATE]    stop the three daemons (by their pid files)
#   eval "$(tools/sweep/slurm_local.sh env [STATE])"   SLURM_CONF for sbatch, squeue, sinfo
# Ports: SLURM_LOCAL_PORT (slurmctld, default 16817) and the next one (slurmd).
set -u
cmd=${1:-}
state=$(mkdir -p "${2:-build/host/slurm-local}" && cd "${2:-build/host/slurm-local}" && pwd)
port=${SLURM_LOCAL_PORT:-16817}
node=$(hostname -s)
die() { echo "slurm_local: $*" >&2; exit 1; }

stop_daemon() {  # stop_daemon NAME PIDFILE
  local pidfile=$2 pid
  [[ -s $pidfile ]] || return 0
  pid=$(cat "$pidfile")
  if kill -0 "$pid" 2>/dev/null; then
    kill -TERM "$pid"
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -0 "$pid" 2>/dev/null && kill -KILL "$pid"
  fi
  rm -f "$pidfile"
}

case $cmd in
  env)
    echo "export SLURM_CONF=$state/slurm.conf"
    ;;
  stop)
    stop_daemon slurmd "$state/slurmd.pid"
    stop_daemon slurmctld "$state/slurmctld.pid"
    stop_daemon munged "$state/munged.pid"
    echo "slurm_local: stopped ($state)"
    ;;
  start)
    [[ $(id -u) -eq 0 ]] || die "needs root (slurmd runs jobs as their user; munged and slurmctld run as root here)"
    for p in munged mungekey slurmctld slurmd sbatch; do
      command -v "$p" >/dev/null || die "$p is missing: apt-get install munge slurm-wlm (tools/setup/debian-packages.txt)"
    done
    "$0" stop "$state" >/dev/null
    mkdir -p "$state/ctld" "$state/spool" "$state/munge"
    chmod 0700 "$state/munge"
    [[ -s $state/munge/munge.key ]] || mungekey --create --keyfile="$state/munge/munge.key" || die "mungekey failed"
    chmod 0600 "$state/munge/munge.key"
    munged --force --socket="$state/munge/socket" --key-file="$state/munge/munge.key" \
      --pid-file="$state/munged.pid" --log-file="$state/munged.log" --seed-file="$state/munge/seed" \
      || die "munged did not start (see $state/munged.log)"
    cpus=$(nproc)
    cat >"$state/slurm.conf" <<CONF
# slurm.conf: one-node cluster of tools/sweep/slurm_local.sh (written by it; state in $state).
ClusterName=sweeplocal
SlurmctldHost=$node(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$state/munge/socket
CredType=cred/munge
StateSaveLocation=$state/ctld
SlurmdSpoolDir=$state/spool
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
SlurmctldLogFile=$state/slurmctld.log
SlurmdLogFile=$state/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
SlurmdTimeout=30
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=sweep Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
    export SLURM_CONF=$state/slurm.conf
    slurmctld -i || die "slurmctld did not start (see $state/slurmctld.log)"
    slurmd -N "$node" || die "slurmd did not start (see $state/slurmd.log)"
    # Wait until the node takes jobs.
    for _ in $(seq 300); do
      st=$(sinfo -h -N -o '%T' 2>/dev/null | head -1)
      [[ $st == idle* || $st == mixed* ]] && break
      sleep 0.2
    done
    [[ $st == idle* || $st == mixed* ]] || die "node $node is '${st:-unknown}' after 60 s (see $state/slurmctld.log, $state/slurmd.log)"
    echo "slurm_local: node $node ($cpus CPUs) up, partition sweep; client commands need:"
    echo "  export SLURM_CONF=$state/slurm.conf"
    ;;
  *)
    sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//' >&2
    exit 2
    ;;
esac
