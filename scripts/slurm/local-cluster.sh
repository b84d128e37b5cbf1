#!/usr/bin/env bash
# A one-node Slurm on this host, to try submit.sh on a laptop and to test it in CI.
#
#   local-cluster.sh start [STATEDIR]   install slurm-wlm and munge if missing (as root, with apt),
#                                       write a slurm.conf for this host under STATEDIR (default: a
#                                       new temporary folder), start munged, slurmctld and slurmd,
#                                       and wait until the node is idle
#   local-cluster.sh stop [STATEDIR]    stop the daemons started there (by their pid files) and
#                                       remove STATEDIR if start created it
#
# Nothing under /etc is changed: the daemons and the clients read STATEDIR/slurm.conf through
# SLURM_CONF, and munged runs with its own key and socket, so a system Slurm or munge is left alone.
# `start` prints the `export SLURM_CONF=...` line that points sbatch, squeue and sinfo at it.
set -euo pipefail

prog=local-cluster.sh
# Where `start` records the folder it made, so that a bare `stop` finds it.
record=${TMPDIR:-/tmp}/chaingrasp-local-slurm.path
# Ports other than Slurm's defaults (6817, 6818), so a system Slurm on the same host is not in the way.
ctld_port=${CHAINGRASP_SLURMCTLD_PORT:-6917}
slurmd_port=${CHAINGRASP_SLURMD_PORT:-6918}

die() {
  echo "$prog: $*" >&2
  exit 1
}

usage() {
  echo "usage: $prog start|stop [STATEDIR]" >&2
  exit 2
}

# Whether the process in pid file $1 is alive.
alive() {
  [[ -s $1 ]] && kill -0 "$(cat "$1")" 2>/dev/null
}

install_if_missing() {
  local missing=()
  command -v slurmctld >/dev/null || missing+=(slurm-wlm)
  command -v munged >/dev/null || missing+=(munge)
  ((${#missing[@]} == 0)) && return 0
  if [[ $(id -u) -ne 0 ]] || ! command -v apt-get >/dev/null; then
    die "missing ${missing[*]}: install them (Debian/Ubuntu: sudo apt-get install ${missing[*]}), then run this again as root"
  fi
  echo "$prog: installing ${missing[*]} with apt-get" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

start() {
  local state=$1 made=$2
  [[ $(id -u) -eq 0 ]] || die "start needs root (the daemons switch users): sudo $0 start"
  install_if_missing
  id munge >/dev/null 2>&1 || die "no 'munge' user (the munge package creates it)"

  local host cpus mem_mb
  host=$(hostname -s)
  cpus=$(nproc)
  # A modest RealMemory: a node that claims more memory than it has is drained.
  mem_mb=$(awk '/^MemTotal:/ {m = int($2 / 1024 / 2); print (m > 2048 ? 2048 : m)}' /proc/meminfo)

  if alive "$state/slurmctld.pid" || alive "$state/slurmd.pid" || alive "$state/munge/munged.pid"; then
    die "$state: daemons already running there; stop them first ($0 stop $state)"
  fi

  # munged checks that the folders on the way to its key and socket are not writable by others.
  chmod 755 "$state"
  runuser -u munge -- test -x "$state" ||
    die "$state: the munge user cannot reach this folder (a parent is not world-searchable); pick another STATEDIR"
  mkdir -p "$state/munge" "$state/ctld" "$state/spool"
  chown munge: "$state/munge"
  chmod 755 "$state/munge"
  if [[ ! -s $state/munge/munge.key ]]; then
    if command -v mungekey >/dev/null; then
      runuser -u munge -- mungekey --create --keyfile="$state/munge/munge.key"
    else
      dd if=/dev/urandom of="$state/munge/munge.key" bs=1024 count=1 status=none
      chown munge: "$state/munge/munge.key"
    fi
    chmod 400 "$state/munge/munge.key"
  fi

  local conf=$state/slurm.conf
  cat >"$conf" <<EOF
# A one-node Slurm written by $prog for host $host; everything it keeps is under $state.
ClusterName=chaingrasp-local
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$state/munge/munge.socket
MpiDefault=none
# No cgroups: this host may not delegate them (containers, virtual machines, laptops without systemd).
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
# Finished jobs stay visible to scontrol for 10 minutes.
MinJobAge=600
StateSaveLocation=$state/ctld
SlurmdSpoolDir=$state/spool
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
SlurmctldLogFile=$state/slurmctld.log
SlurmdLogFile=$state/slurmd.log
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
  # slurmd (22.05 and later) sets up a cgroup plugin even when no cgroup plugin is configured;
  # 24.05 can switch it off, older versions autodetect it, and must not wait for systemd to
  # delegate cgroup v2 to them (IgnoreSystemd).
  local version
  version=$(slurmd -V | awk '{split($NF, v, "."); print v[1] * 100 + v[2]}')
  if ((version >= 2405)); then
    echo "CgroupPlugin=disabled" >"$state/cgroup.conf"
  else
    printf 'CgroupPlugin=autodetect\nIgnoreSystemd=yes\n' >"$state/cgroup.conf"
  fi
  if [[ $made == yes ]]; then
    printf '%s\n' "$state" >"$record"
    touch "$state/.made-by-start"
  fi

  export SLURM_CONF=$conf
  runuser -u munge -- munged \
    --key-file="$state/munge/munge.key" \
    --socket="$state/munge/munge.socket" \
    --pid-file="$state/munge/munged.pid" \
    --log-file="$state/munge/munged.log" \
    --seed-file="$state/munge/munged.seed" ||
    die "munged did not start; see $state/munge/munged.log"
  slurmctld -f "$conf" || die "slurmctld did not start; see $state/slurmctld.log"
  slurmd -f "$conf" || die "slurmd did not start; see $state/slurmd.log"

  # Bounded wait until the node takes jobs.
  local t node_state=
  for ((t = 0; t < 60; t++)); do
    node_state=$(sinfo -h -n "$host" -o %t 2>/dev/null || true)
    [[ $node_state == idle ]] && break
    sleep 1
  done
  if [[ $node_state != idle ]]; then
    echo "$prog: node $host is '${node_state:-not reported}' after 60 s; logs:" >&2
    tail -n 20 "$state/slurmctld.log" "$state/slurmd.log" >&2 || true
    stop "$state"
    exit 1
  fi
  echo "$prog: one-node Slurm up on $host ($cpus CPUs, partition 'local'); state in $state"
  echo "export SLURM_CONF=$conf"
}

stop() {
  local state=$1 name pid_file pid t
  for name in slurmd slurmctld munge/munged; do
    pid_file=$state/$name.pid
    if alive "$pid_file"; then
      pid=$(cat "$pid_file")
      kill "$pid"
      for ((t = 0; t < 100; t++)); do
        kill -0 "$pid" 2>/dev/null || break
        sleep 0.1
      done
      if kill -0 "$pid" 2>/dev/null; then
        kill -9 "$pid" 2>/dev/null || true
      fi
      echo "$prog: stopped ${name#munge/} ($pid)"
    fi
  done
  if [[ -e $state/.made-by-start ]]; then
    rm -rf "$state"
    if [[ -f $record && $(cat "$record") == "$state" ]]; then
      rm -f "$record"
    fi
  fi
}

(($# >= 1 && $# <= 2)) || usage
case $1 in
  start)
    if (($# == 2)); then
      mkdir -p "$2"
      start "$(cd "$2" && pwd)" no
    else
      start "$(mktemp -d "${TMPDIR:-/tmp}/chaingrasp-slurm.XXXXXX")" yes
    fi
    ;;
  stop)
    if (($# == 2)); then
      [[ -d $2 ]] || die "$2: no such folder"
      stop "$(cd "$2" && pwd)"
    else
      [[ -f $record ]] || die "no cluster recorded in $record; give its STATEDIR"
      stop "$(cat "$record")"
    fi
    ;;
  *) usage ;;
esac
