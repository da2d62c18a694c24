#!/usr/bin/env bash
# make bench: every benchmark of tools/bench.py, results under results/bench/ (git-ignored).
# Not part of make test (a smoke run at tiny sizes is: test/test_bench_smoke.py).
#   bash tools/bench.sh [--quick] [--only throughput,latency,overload,logger,detector,training]
set -euo pipefail
cd "$(dirname "$0")/.."
# shellcheck disable=SC1091
source env.sh
export MPLBACKEND=Agg GLOG_minloglevel=2 TF_CPP_MIN_LOG_LEVEL=2
out=results/bench
args=("$@")
for ((i = 0; i < ${#args[@]}; i++)); do
  [ "${args[$i]}" = --out ] && out=${args[$((i + 1))]:-$out}
done
mkdir -p "$out"
python tools/bench.py "$@" 2> >(grep -v -e '^W0000' -e '^INFO: Created TensorFlow' -e '^WARNING: All log messages' >&2)
echo
cat "$out/summary.txt"
echo "tables: $out/summary.md; plots: $out/*.png"
