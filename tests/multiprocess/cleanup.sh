# Sourced by the multi-process tests: what a run leaves behind, seen by the PIDs it started and by /dev/shm.
#   shm_snapshot FILE             the names in /dev/shm now, into FILE
#   pids_alive PIDFILE            "PID (NAME)" of every process of the file's processes' groups still alive
#                                 (PIDFILE: "PID ..." per line, softloop-run --pid-file; each process leads its group)
#   cleanup_problems PIDFILE SNAP [WAIT_S]
#                                 after up to WAIT_S (default 3) seconds for the processes to go, prints one line per
#                                 process still alive and per /dev/shm entry new since SNAP that no live process holds
#                                 (another test's segments are held by their process); prints nothing when clean

shm_snapshot() { ls -1 /dev/shm | sort >"$1"; }

pids_alive() {
  [ -s "$1" ] || return 0
  # one pass over the process table: every live process whose pid or process group is a listed pid
  ps -e -o pid=,pgid= | awk 'NR == FNR { name[$1] = $3 == "" ? $2 : $2 " " $3; next }
                             ($1 in name) { print $1 " (" name[$1] ")"; next }
                             ($2 in name) { print $1 " (child of " name[$2] ")" }' "$1" -
}

shm_held() { grep -qsF -- "$1" /proc/[0-9]*/maps || ls -l /proc/[0-9]*/fd 2>/dev/null | grep -qF -- "$1"; }

cleanup_problems() {
  local pidfile=$1 snap=$2 wait_s=${3:-3} k left name
  for k in $(seq $((wait_s * 10))); do
    left=$(pids_alive "$pidfile")
    [ -z "$left" ] && break
    sleep 0.1
  done
  [ -n "$left" ] && echo "$left" | sed 's/^/process left running: /'
  for name in $(comm -13 "$snap" <(ls -1 /dev/shm | sort)); do
    shm_held "/dev/shm/$name" || echo "left in /dev/shm: $name"
  done
  return 0
}
