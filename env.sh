# Source this file (`source env.sh`) for a shell where roscore, roslaunch sk_tracking,
# rosrun sk_tracking and rostest sk_tracking work, with the project's venv first on PATH.
_sk_root="$(cd "$(dirname "${BASH_SOURCE[0]:-$0}")" && pwd)"
if [ ! -f "$_sk_root/build/devel/setup.bash" ]; then
  echo "sk_tracking: not set up yet; run 'make setup' in $_sk_root first" >&2
  return 1 2>/dev/null || exit 1
fi
# ROS's setup scripts read unset variables: lift `set -u` while they run.
case $- in *u*) _sk_nounset=1; set +u ;; *) _sk_nounset=0 ;; esac
# shellcheck disable=SC1091
source "$_sk_root/.venv/bin/activate"
# shellcheck disable=SC1091
source "$_sk_root/build/devel/setup.bash"
export SK_TRACKING_MEDIA="${SK_TRACKING_MEDIA:-$_sk_root/.cache/media}"
export PYTHONUNBUFFERED=1
[ "$_sk_nounset" = 1 ] && set -u
unset _sk_root _sk_nounset
