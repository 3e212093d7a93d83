#!/bin/bash
# start_slurm.sh DIR: a real single-node Slurm on this machine for the integration test of
# `gouge sweep --backend slurm` (test_slurm_sweep.cpp), as shared/SLURM-LOCAL.md found
# to work on Debian 12 as root.
#
#   1. Installs what is missing: Debian's slurmctld, slurmd, slurm-client and munge (the parts
#      of slurm-wlm a one-node cluster needs), non-interactively, `apt-get update` only when
#      the package lists do not know them or the install fails on stale lists.
#   2. munge: a key at /etc/munge/munge.key when there is none, and munged when none answers.
#      munged is shared by everything on the machine (its socket is in /run/munge), so one
#      that was running already is used and left running; one started here is noted in
#      DIR/munged.started for stop_slurm.sh.
#   3. DIR/slurm.conf (SLURM_CONF points to it; nothing under /etc/slurm is read or written):
#      this host as controller and only node, all its CPUs, non-default ports, state, spool,
#      pid and log files under DIR, no cgroups, no accounting.
#   4. slurmctld and slurmd, unless the ones of DIR's pid files are alive; waits until sinfo
#      shows the node idle.
#   5. Prints the environment the test needs, as NAME=VALUE lines after a line "environment:".
#
# Exit 0 when Slurm answers; otherwise non-zero with the reason on stdout (the test skips with
# it). Safe to run again on the same DIR: it starts only what is not running.
#
# Environment:
#   GOUGE_SLURM_FORCE_SKIP=1   fail at once, to exercise the test's skip path
#   GOUGE_SLURM_NO_INSTALL=1   never install packages: fail when they are missing
#   GOUGE_SLURM_CTLD_PORT, GOUGE_SLURM_D_PORT   the ports (default 26817 and 26818: not
#                              6817/6818, so that a system Slurm on this machine is not met)
#   GOUGE_SLURM_TIMEOUT        seconds to wait for the node to be idle (default 60)
set -u

fail() {
  echo "start_slurm.sh: $*"
  exit 1
}

[ $# -eq 1 ] || fail "usage: start_slurm.sh DIR"
if [ "${GOUGE_SLURM_FORCE_SKIP:-0}" = "1" ]; then
  fail "GOUGE_SLURM_FORCE_SKIP=1: not starting Slurm"
fi
mkdir -p "$1" || fail "cannot create $1"
dir=$(cd "$1" && pwd) || fail "cannot enter $1"
ctld_port=${GOUGE_SLURM_CTLD_PORT:-26817}
d_port=${GOUGE_SLURM_D_PORT:-26818}
timeout=${GOUGE_SLURM_TIMEOUT:-60}

# --- 1. Packages --------------------------------------------------------------------------------
packages="slurmctld slurmd slurm-client munge"
commands="slurmctld slurmd sbatch squeue sinfo munged munge unmunge"
missing() {
  local command
  for command in $commands; do
    command -v "$command" > /dev/null 2>&1 || [ -x "/usr/sbin/$command" ] || return 0
  done
  return 1
}
if missing; then
  [ "${GOUGE_SLURM_NO_INSTALL:-0}" = "1" ] && fail "Slurm or munge is not installed" \
    "(one of: $commands) and GOUGE_SLURM_NO_INSTALL=1"
  [ "$(id -u)" -eq 0 ] || fail "Slurm or munge is not installed and this is not root:" \
    "apt-get install -y --no-install-recommends $packages"
  command -v apt-get > /dev/null || fail "Slurm or munge is not installed and there is no apt-get"
  export DEBIAN_FRONTEND=noninteractive
  # Another apt on the machine holds the lock for a while: wait for it rather than fail.
  apt_options=(-o DPkg::Lock::Timeout=120 -o Dpkg::Options::=--force-confdef
    -o Dpkg::Options::=--force-confold)
  log="$dir/apt.log"
  echo "start_slurm.sh: installing $packages (log: $log)"
  # A fresh machine may have no package lists at all; stale ones fail the download below.
  if ! apt-cache show slurmctld > /dev/null 2>&1; then
    apt-get "${apt_options[@]}" update > "$log" 2>&1 || fail "apt-get update failed: $(tail -5 "$log")"
  fi
  # shellcheck disable=SC2086 # $packages is a list of words
  if ! apt-get "${apt_options[@]}" install -y --no-install-recommends $packages >> "$log" 2>&1; then
    apt-get "${apt_options[@]}" update >> "$log" 2>&1 || fail "apt-get update failed: $(tail -5 "$log")"
    # shellcheck disable=SC2086
    apt-get "${apt_options[@]}" install -y --no-install-recommends $packages >> "$log" 2>&1 ||
      fail "apt-get install $packages failed: $(tail -5 "$log")"
  fi
  missing && fail "installed $packages, but one of $commands is still missing"
fi
PATH=$PATH:/usr/sbin:/sbin
[ "$(id -u)" -eq 0 ] || fail "slurmd must run as root (SlurmUser=root), and this is not root"

# --- 2. munge -----------------------------------------------------------------------------------
munge_answers() { munge -n 2> /dev/null | unmunge > /dev/null 2>&1; }
if ! munge_answers; then
  id munge > /dev/null 2>&1 || fail "there is no user munge (the munge package makes it)"
  key=/etc/munge/munge.key
  mkdir -p /etc/munge /run/munge /var/lib/munge /var/log/munge
  if [ ! -s "$key" ]; then
    # 1024 random bytes, as mungekey makes; readable by munge alone, or munged refuses it.
    dd if=/dev/urandom of="$key" bs=1024 count=1 status=none || fail "cannot write $key"
  fi
  chown munge:munge /etc/munge "$key" /run/munge /var/lib/munge /var/log/munge
  chmod 0700 /etc/munge
  chmod 0400 "$key"
  chmod 0755 /run/munge
  # A munged that died leaves its pid file and socket, which the new one would refuse.
  rm -f /run/munge/munged.pid /run/munge/munge.socket.2 /run/munge/munge.socket.2.lock
  output=$(runuser -u munge -- munged 2>&1) || fail "munged did not start: $output"
  for _ in $(seq 50); do
    munge_answers && break
    sleep 0.1
  done
  munge_answers || fail "munged started, but munge -n | unmunge fails: $(munge -n 2>&1 | unmunge 2>&1)"
  cp /run/munge/munged.pid "$dir/munged.started"
fi

# --- 3. slurm.conf ------------------------------------------------------------------------------
host=$(hostname -s)
cpus=$(nproc)
# RealMemory a little below the machine's (MiB): slurmd drains a node that has less than it is
# said to have.
memory=$(awk '/^MemTotal:/ { printf "%d", $2 / 1024 * 0.9 }' /proc/meminfo)
if [ -z "$host" ] || [ "$cpus" -lt 1 ] || [ "${memory:-0}" -lt 1 ]; then
  fail "cannot tell the host name ($host), CPUs ($cpus) or memory ($memory MiB)"
fi
mkdir -p "$dir/state" "$dir/spool" "$dir/log"
conf=$dir/slurm.conf
# The node's address is given, so the host name needs no DNS; 127.0.0.1 keeps all traffic on
# the loopback.
cat > "$conf.tmp" << EOF
# Written by gouge's tests/slurm/start_slurm.sh: a one-node Slurm on $host for the tests.
ClusterName=gouge-test
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$ctld_port
SlurmdPort=$d_port
AuthType=auth/munge
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
# No cgroups (a container has no delegated hierarchy) and no accounting storage.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SwitchType=switch/none
MpiDefault=none
MailProg=/bin/true
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
# A node that was down comes back by itself when its slurmd registers again.
ReturnToService=2
# Short test jobs: finished ones leave the queue soon, and the scheduler looks often.
MinJobAge=5
SchedulerParameters=sched_interval=2
NodeName=$host NodeAddr=127.0.0.1 NodeHostname=$host CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=gouge-test Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
mv "$conf.tmp" "$conf"
export SLURM_CONF=$conf

# --- 4. The daemons -----------------------------------------------------------------------------
# Whether the daemon of a pid file runs (a zombie does not: init may reap it late).
alive() {
  local pid
  [ -s "$1" ] && pid=$(cat "$1") && kill -0 "$pid" 2> /dev/null &&
    [ "$(awk '{ print $3 }' "/proc/$pid/stat" 2> /dev/null)" != "Z" ]
}
logs() {
  echo "--- $dir/log/slurmctld.log:"
  tail -15 "$dir/log/slurmctld.log" 2> /dev/null
  echo "--- $dir/log/slurmd.log:"
  tail -15 "$dir/log/slurmd.log" 2> /dev/null
}
port_taken() { ss -Htln "sport = :$1" 2> /dev/null | grep -q .; }
if ! alive "$dir/slurmctld.pid"; then
  port_taken "$ctld_port" && fail "port $ctld_port (SlurmctldPort) is taken by another" \
    "program; choose another with GOUGE_SLURM_CTLD_PORT"
  output=$(slurmctld -f "$conf" 2>&1) || fail "slurmctld did not start: $output
$(logs)"
fi
if ! alive "$dir/slurmd.pid"; then
  port_taken "$d_port" && fail "port $d_port (SlurmdPort) is taken by another program;" \
    "choose another with GOUGE_SLURM_D_PORT"
  output=$(slurmd -f "$conf" 2>&1) || fail "slurmd did not start: $output
$(logs)"
fi

state=""
for _ in $(seq $((timeout * 2))); do
  state=$(sinfo -h -N -n "$host" -o %T 2> /dev/null)
  [ "$state" = "idle" ] && break
  # A node left down by an earlier run on this DIR is brought back at once.
  case "$state" in down* | drain*) scontrol update NodeName="$host" State=RESUME > /dev/null 2>&1 ;; esac
  sleep 0.5
done
[ "$state" = "idle" ] || fail "the node $host is not idle after $timeout s (sinfo: '$state')
$(logs)"

# --- 5. What the test needs -----------------------------------------------------------------------
echo "start_slurm.sh: Slurm $(sinfo -V 2> /dev/null | awk '{ print $2 }') on $host: $cpus CPUs," \
  "$memory MiB, controller port $ctld_port, slurmd port $d_port, files in $dir"
echo "environment:"
echo "SLURM_CONF=$conf"
echo "SLURM_NODE=$host"
echo "SLURM_REAL_MEMORY=$memory"
