#!/bin/bash
# stop_slurm.sh DIR: stops what start_slurm.sh DIR started — slurmd and slurmctld by the pids in
# DIR's pid files, and munged only when DIR/munged.started says it was started there (a munged
# that was running before is someone else's). Safe to run again, or on a DIR where nothing
# runs; exit 0 unless a daemon would not stop.
set -u

[ $# -eq 1 ] || {
  echo "usage: stop_slurm.sh DIR"
  exit 2
}
dir=$1
status=0

# Whether the process is alive; a zombie is not (a daemon's parent is init, which may reap it
# late).
running() {
  kill -0 "$1" 2> /dev/null && [ "$(awk '{ print $3 }' "/proc/$1/stat" 2> /dev/null)" != "Z" ]
}

# Stops the process of a pid file, if it is alive and is the expected program (a pid file
# left from an earlier boot may name an unrelated process by now); waits up to 10 s, then
# SIGKILL.
stop() {
  local pid_file=$1 program=$2 pid
  [ -s "$pid_file" ] || return 0
  pid=$(cat "$pid_file")
  if ! running "$pid" || [ "$(cat "/proc/$pid/comm" 2> /dev/null)" != "$program" ]; then
    rm -f "$pid_file"
    return 0
  fi
  kill -TERM "$pid"
  for _ in $(seq 100); do
    running "$pid" || break
    sleep 0.1
  done
  if running "$pid"; then
    kill -KILL "$pid" 2> /dev/null
    sleep 0.2
  fi
  if running "$pid"; then
    echo "stop_slurm.sh: $program ($pid) does not stop"
    status=1
    return
  fi
  rm -f "$pid_file"
  echo "stop_slurm.sh: stopped $program ($pid)"
}

# Jobs of this cluster still queued or running (a test that failed half-way) go first, so that
# no slurmstepd outlives its slurmd.
if [ -s "$dir/slurmctld.pid" ] && kill -0 "$(cat "$dir/slurmctld.pid")" 2> /dev/null; then
  SLURM_CONF=$dir/slurm.conf scancel --user="$(id -un)" > /dev/null 2>&1
  for _ in $(seq 50); do
    [ -z "$(SLURM_CONF=$dir/slurm.conf squeue -h -o %i 2> /dev/null)" ] && break
    sleep 0.2
  done
fi

# slurmd first: the controller would otherwise mark the node down on the way.
stop "$dir/slurmd.pid" slurmd
stop "$dir/slurmctld.pid" slurmctld
stop "$dir/munged.started" munged
exit $status
