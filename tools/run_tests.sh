#!/usr/bin/env bash
# Runs every pytest test (test/test_*.py) and every rostest (test/*.test), then prints one
# closing line "N passed, N failed" over both. Exit status is non-zero on any failure.
#   --unit   pytest only        --ros   rostests only
set -uo pipefail
cd "$(dirname "$0")/.."
# shellcheck disable=SC1091
source env.sh
export MPLBACKEND=Agg
# GLOG/absl output from MediaPipe is noise in test logs.
export GLOG_minloglevel=2 TF_CPP_MIN_LOG_LEVEL=2
# Keep test logs and the ROS home inside the build cache, not in ~/.ros.
export ROS_HOME="$(pwd)/.cache/ros_home"
mkdir -p "$ROS_HOME" .cache/test-results

run_unit=1; run_ros=1
case "${1:-}" in
  --unit) run_ros=0 ;;
  --ros) run_unit=0 ;;
esac

passed=0; failed=0; skipped=0
if [ $run_unit = 1 ]; then
  python -m pytest test -q -p no:cacheprovider --junitxml=.cache/test-results/pytest.xml
  rc=$?
  read -r p f s < <(python - <<'PY'
import xml.etree.ElementTree as ET
r = ET.parse('.cache/test-results/pytest.xml').getroot()
s = r if r.tag == 'testsuite' else r.find('testsuite')
t, f, e, sk = (int(s.get(k, 0)) for k in ('tests', 'failures', 'errors', 'skipped'))
print(t - f - e - sk, f + e, sk)
PY
)
  passed=$((passed + p)); failed=$((failed + f)); skipped=$((skipped + s))
  if [ $rc -ne 0 ] && [ "$f" = 0 ]; then failed=$((failed + 1)); fi  # collection errors
fi
if [ $run_ros = 1 ]; then
  for t in test/*.test; do
    [ -e "$t" ] || continue
    name=$(basename "$t")
    echo "=== rostest $name"
    log=".cache/test-results/${name%.test}.log"
    # No --text: with it rostest exits 0 even when a test fails. The log's own
    # RESULT line is checked too.
    if rostest sk_tracking "$name" > "$log" 2>&1 && grep -q 'RESULT: SUCCESS' "$log"; then
      echo "PASS rostest $name"; passed=$((passed + 1))
    else
      echo "FAIL rostest $name"; failed=$((failed + 1))
      tail -60 "$log"
    fi
  done
fi
echo
echo "total: $passed passed, $failed failed, $skipped skipped"
[ $failed -eq 0 ]
