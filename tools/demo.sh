#!/usr/bin/env bash
# The main job, end to end, on an embedded default input (no camera needed):
#   1. record labelled landmark rows from the demo video (Sports2D's, fetched by set-up),
#      jumping-jack spans labelled in config/demo_labels.csv (UP, OUT, DOWN);
#      and again without the last 30% of each class's labelled time (held back);
#   2. train the four classifiers, keep the best: on every labelled frame (the model that
#      drives), and on all but the held-back ones, which that second model is evaluated on
#      (frames it never saw, unlike a random test split of near-duplicate neighbours);
#   3. play the performance (config/demo_performance.yaml: spans of the same video's real
#      frames, arms up 3 s, arms out 1.1 s, arms up 3 s, arms down, person leaves) through
#      publisher -> detector -> robot control -> simulated Husky, in video time: every
#      frame processed, ROS time = the video's time, so every machine drives the same path;
#   4. print what happened, planned path beside the driven one; pictures in results/demo/.
# SOURCE=0 (a camera) records class by class instead (UP, OUT, DOWN; follow the log) and
# drives from the camera in wall-clock time.
set -euo pipefail
cd "$(dirname "$0")/.."
# shellcheck disable=SC1091
source env.sh
export GLOG_minloglevel=2 TF_CPP_MIN_LOG_LEVEL=2 MPLBACKEND=Agg
OUT="${SK_DEMO_DIR:-$(pwd)/results/demo}"
DATA="$OUT/data"
VIDEO="$(pwd)/.cache/media/sports2d_demo.mp4"
SOURCE="${SOURCE:-$VIDEO}"
ROI="${ROI-350,0,650,500}"
rm -rf "$OUT"
mkdir -p "$DATA"

echo "== 1/3 record: landmarks of labelled frames -> $DATA/demo.csv"
if [ "$SOURCE" = "$VIDEO" ]; then
  python -m sk_tracking record --source "$SOURCE" --roi "$ROI" --solution pose \
    --labels config/demo_labels.csv --project demo --data-dir "$DATA"
  echo "== 1/3 record again, the last 30% of each class's time held back -> $DATA/demo_held_out.csv"
  python -m sk_tracking record --source "$SOURCE" --roi "$ROI" --solution pose \
    --labels config/demo_labels.csv --project demo_held_out --data-dir "$DATA" \
    --hold-back 0.3 --held-back-labels "$DATA/held_back_labels.csv"
else
  ROI=""
  python -m sk_tracking record --source "$SOURCE" --solution pose --classes UP,OUT,DOWN \
    --samples-per-class 60 --countdown 3 --project demo --data-dir "$DATA"
fi

echo "== 2/3 train: four classifiers, the best kept"
python -m sk_tracking train --csv "$DATA/demo.csv" --data-dir "$DATA" --no-progress \
  --report-json "$DATA/train_report.json"
cp "$DATA/train_report.json" "$OUT/train_report.json"  # (train writes only inside its data directory)
MODEL_FIGURES=(train_report:="$OUT/train_report.json")
if [ "$SOURCE" = "$VIDEO" ]; then
  echo "== 2/3 train without the held-back frames, evaluate on them"
  python -m sk_tracking train --csv "$DATA/demo_held_out.csv" --data-dir "$DATA" --no-progress
  python -m sk_tracking evaluate "$SOURCE" --roi "$ROI" --solution pose --model demo_held_out --data-dir "$DATA" \
    --labels "$DATA/held_back_labels.csv" --json held_back.json --contact-sheet held_back_misread.png
  cp "$DATA/held_back.json" "$DATA/held_back_misread.png" "$OUT/"
  MODEL_FIGURES+=(held_back:="$OUT/held_back.json")
fi

PORT="${ROS_PORT:-11311}"
export ROS_MASTER_URI="http://localhost:$PORT"
if [ "$SOURCE" = "$VIDEO" ]; then
  echo "== 3/3 detect and drive the simulated base: the performance, in video time"
  DRIVE=(performance:="$(pwd)/config/demo_performance.yaml" video_time:=true)
else
  echo "== 3/3 detect and drive the simulated base from $SOURCE (wall-clock time; Ctrl-C ends)"
  DRIVE=(source:="$SOURCE" video_time:=false)
fi
# The monitor ends the launch as Ctrl-C would once it has written the summary: exit 0.
# (The filter only drops PyBullet's and MediaPipe's start-up chatter.)
set +e
# WORKERS=N: the publisher's MediaPipe workers (demo.launch's default otherwise)
[ -z "${WORKERS:-}" ] || DRIVE+=(workers:="$WORKERS")
DRIVE_START=$(date +%s.%N)
roslaunch -p "$PORT" --screen sk_tracking demo.launch "${DRIVE[@]}" \
  model:=demo data_dir:="$DATA" out_dir:="$OUT" "${MODEL_FIGURES[@]}" 2>&1 \
  | grep -vE 'b3Warning|inertial|^W0000|^I0000|XNNPACK|absl::InitializeLog'
launch_status=${PIPESTATUS[0]}
python -c "import sys, time; print('demo: the drive took %.1f s of wall time' % (time.time() - float(sys.argv[1])))" "$DRIVE_START"
set -e
[ "$launch_status" -eq 0 ] || { echo "demo: roslaunch exited with $launch_status" >&2; exit 1; }
test -f "$OUT/summary.txt" || { echo "demo: no summary was written" >&2; exit 1; }
echo "pictures: $OUT/path.png and $OUT/frames/"
