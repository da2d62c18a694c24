#!/usr/bin/env bash
# Runs every pytest test (test/test_*.py) and every rostest (test/*.test), then prints one
# closing line "N passed, N failed" over both. Exit status is non-zero on any failure.
#   --fast   pytest tests marked neither system nor slow (pytest.ini), no rostests
#   --unit   every pytest test          --ros [NAME.test ...]   the rostests (or only those)
# SK_TEST_JOBS (default: the number of cores) is how many jobs run at once: pytest is one
# job, each rostest another (each rostest starts its own master on a free port). A .test
# file holding the line "<!-- run_tests: alone -->" runs after the others, by itself.
# Per-file pytest times go to .cache/test-results/file-times.tsv (test/file_budget.py: an
# unmarked file over its budget is a failure), rostest times to rostest-times.tsv (read
# back next run: the longest rostests start first).
set -uo pipefail
cd "$(dirname "$0")/.."
# shellcheck disable=SC1091
source env.sh
export MPLBACKEND=Agg
# GLOG/absl output from MediaPipe is noise in test logs.
export GLOG_minloglevel=2 TF_CPP_MIN_LOG_LEVEL=2
# Keep test logs and the ROS home inside the build cache, not in ~/.ros.
export ROS_HOME="$(pwd)/.cache/ros_home"
results=.cache/test-results
mkdir -p "$ROS_HOME" "$results"
jobs_max=${SK_TEST_JOBS:-$(nproc)}
case "$jobs_max" in ''|*[!0-9]*|0) echo "SK_TEST_JOBS must be a positive integer, got '$jobs_max'" >&2; exit 2 ;; esac

run_unit=1; run_ros=1; select=()
mode=${1:-all}
case "$mode" in
  --fast) run_ros=0; select=(-m 'not system and not slow'); shift ;;
  --unit) run_ros=0; shift ;;
  --ros) run_unit=0; shift ;;
  all) ;;
  *) mode=bad ;;
esac
if [ "$mode" = bad ] || { [ $# -gt 0 ] && [ "$mode" != --ros ]; }; then
  echo "usage: tools/run_tests.sh [--fast|--unit|--ros [NAME.test ...]]" >&2; exit 2
fi

start_s=$(date +%s)
rm -f "$results"/*.result "$results/pytest.rc"

pytest_job() {
  python -m pytest test -q -p no:cacheprovider "${select[@]}" --junitxml="$results/pytest.xml" \
    --file-times="$results/file-times.tsv" > "$results/pytest.log" 2>&1
  echo $? > "$results/pytest.rc"
}

# One rostest: its log, then "<name> <PASS|FAIL> <wall s>" in its .result file.
rostest_job() {
  local name=$1 log="$results/${1%.test}.log" t0 t1 verdict=FAIL
  t0=$(date +%s.%N)
  # No --text: with it rostest exits 0 even when a test fails. The log's own
  # RESULT line is checked too.
  if rostest sk_tracking "$name" > "$log" 2>&1 && grep -q 'RESULT: SUCCESS' "$log"; then verdict=PASS; fi
  t1=$(date +%s.%N)
  echo "$name $verdict $(python3 -c "print('%.1f' % ($t1 - $t0))")" > "$results/${name%.test}.result"
  echo "$verdict rostest $name"
}

for name in "$@"; do
  [ -f "test/$name" ] || { echo "no such rostest: test/$name" >&2; exit 2; }
done

# The rostests, longest first: by the last run's times, else by their declared time-limit
# (a fresh clone), the "alone" ones apart.
pool=(); alone=()
if [ $run_ros = 1 ]; then
  while read -r name; do
    if grep -q '<!-- run_tests: alone -->' "test/$name"; then alone+=("$name"); else pool+=("$name"); fi
  done < <(python3 - "$results/rostest-times.tsv" "$@" <<'PY'
import glob, os, re, sys
last = {}
if os.path.exists(sys.argv[1]):
    for line in open(sys.argv[1]):
        name, wall = line.split()
        last[name] = float(wall)
def expected_s(path):
    name = os.path.basename(path)
    if name in last:
        return last[name]
    with open(path) as f:
        limits = [float(v) for v in re.findall(r'time-limit="([0-9.]+)"', f.read())]
    return sum(limits) if limits else 60.0  # rostest's own default time-limit
chosen = sys.argv[2:] or sorted(os.path.basename(p) for p in glob.glob('test/*.test'))
for path in sorted((os.path.join('test', n) for n in chosen), key=lambda p: (-expected_s(p), p)):
    print(os.path.basename(path))
PY
)
fi

wait_slot() {  # until fewer than $1 jobs run
  while [ "$(jobs -rp | wc -l)" -ge "$1" ]; do wait -n; done
}
if [ $run_unit = 1 ]; then
  echo "=== pytest ${select[*]} (log: $results/pytest.log)"
  pytest_job &
fi
for name in "${pool[@]}"; do
  wait_slot "$jobs_max"
  rostest_job "$name" &
done
wait_slot 1
wait
for name in "${alone[@]}"; do
  rostest_job "$name"
done

passed=0; failed=0; skipped=0
if [ $run_unit = 1 ]; then
  rc=$(cat "$results/pytest.rc" 2>/dev/null || echo 1)
  tail -60 "$results/pytest.log"
  read -r p f s < <(python - <<'PY'
import xml.etree.ElementTree as ET
r = ET.parse('.cache/test-results/pytest.xml').getroot()
s = r if r.tag == 'testsuite' else r.find('testsuite')
t, f, e, sk = (int(s.get(k, 0)) for k in ('tests', 'failures', 'errors', 'skipped'))
print(t - f - e - sk, f + e, sk)
PY
)
  # A test file whose unmarked tests took more than the budget (test/file_budget.py).
  over=$(awk -F'\t' 'NR > 1 && $7 == "over"' "$results/file-times.tsv" 2>/dev/null | wc -l)
  passed=$((passed + p)); failed=$((failed + f + over)); skipped=$((skipped + s))
  if [ "$rc" -ne 0 ] && [ "$f" = 0 ] && [ "$over" = 0 ]; then failed=$((failed + 1)); fi  # collection errors
fi
if [ $run_ros = 1 ]; then
  # This run's times replace the earlier ones of the same rostests.
  cat "$results"/*.result 2>/dev/null | awk '{print $1, $3}' | cat - "$results/rostest-times.tsv" 2>/dev/null \
    | awk '!seen[$1]++' | sort > "$results/rostest-times.tsv.new"
  mv "$results/rostest-times.tsv.new" "$results/rostest-times.tsv"
  for name in "${pool[@]}" "${alone[@]}"; do
    if grep -q ' PASS ' "$results/${name%.test}.result"; then
      passed=$((passed + 1))
    else
      failed=$((failed + 1))
      echo "=== FAIL rostest $name"
      tail -60 "$results/${name%.test}.log"
    fi
  done
fi
echo
echo "wall time: $(( $(date +%s) - start_s )) s, $jobs_max jobs at once"
echo "total: $passed passed, $failed failed, $skipped skipped"
[ $failed -eq 0 ]
