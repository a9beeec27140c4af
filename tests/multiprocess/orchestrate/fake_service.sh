#!/usr/bin/env bash
# A stand-in for a softloop service in orchestrator tests. It accepts the command line softloop-run generates,
# writes what the real service would leave in the phase folder, and behaves as --fake-behave says:
#   physics  simulate briefly, then exit 0          crash   exit 3 after a moment
#   serve    run until SIGTERM, then exit 0         segv    die of SIGSEGV after a moment
#   trainer  write the model files and exit 0       stubborn  ignore SIGTERM
behave=serve tracking="" out="" progress="" report=""
while [ $# -gt 0 ]; do
  case $1 in
    --fake-behave) behave=$2; shift ;;
    --tracking-csv) tracking=$2; shift ;;
    --out) out=$2; shift ;;
    --progress) progress=$2; shift ;;
    --report) report=$2; shift ;;
  esac
  shift
done
finish() {
  if [ -n "$tracking" ]; then
    {
      echo "t_s,xd_x_m,xd_y_m,xd_z_m,x_x_m,x_y_m,x_z_m,tau_0_N,tau_1_N,tau_2_N"
      echo "0.00,0,0,0,0.003,0,0,0,0,0"
      echo "0.01,0,0,0,0,0.004,0,0,0,0"
    } >"$tracking"
  fi
  [ -n "$report" ] && echo '{"process": "fake", "counters": {"steps": "7"}}' >"$report"
  exit 0
}
case $behave in
  physics)  # a report with a loop latency as a real-time physics writes it: 5 commands, 2 within 10 us, 3 within 200 us
    [ -n "$progress" ] && echo 0.5 >"$progress"; sleep 0.5
    [ -n "$report" ] && echo '{"process": "physics", "counters": {"steps": "7", "loop_latency_samples": "5",
      "loop_latency_p50_ns": "150000", "loop_latency_p99_ns": "180000", "loop_latency_max_ns": "180000",
      "loop_latency_le_10us": "2", "loop_latency_le_200us": "3"}}' >"$report"
    exit 0 ;;
  trainer) sleep 0.2; mkdir -p "$out"; for k in forward1 forward2 inverse inverse2; do echo $k >"$out/$k.pb"; done; echo data >"$out/dataset.pb"; finish ;;
  crash) sleep 0.3; echo "fake: giving up" >&2; exit 3 ;;
  segv) sleep 0.3; kill -SEGV $$ ;;
  stubborn) trap '' TERM; while true; do sleep 0.05; done ;;
  serve) trap finish TERM INT; while true; do sleep 0.05; done ;;
esac
