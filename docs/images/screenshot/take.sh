#!/usr/bin/env bash
# Screenshot a recording in the Rerun web viewer of the installed rerun-sdk, in headless Chromium
# (software WebGL: this machine has no GPU). Needs Debian's chromium and node; playwright-core
# drives the browser (npm, no browser download).
# Usage: docs/images/screenshot/take.sh RECORDING.rrd OUT.png [TIME_FRACTION]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../../.." && pwd)
rrd=$(realpath "$1"); out=$(realpath -m "$2"); fraction=${3:-0.45}
work=$(mktemp -d)
# The viewer runs in a process group of its own: `rerun` is a wrapper that starts the binary.
trap 'kill -- "-$viewer" 2>/dev/null || true; rm -rf "$work"' EXIT
(cd "$work" && npm init -y >/dev/null && npm install --silent playwright-core@1.64.1 >/dev/null)
cp "$here/shot.js" "$work/"
if curl -sf -o /dev/null http://127.0.0.1:9090/; then
  echo "take.sh: port 9090 is taken (another viewer?)" >&2
  exit 1
fi
CI=1 setsid "$repo/.venv/bin/rerun" "$rrd" --web-viewer --web-viewer-port 9090 --port 9876 >"$work/viewer.log" 2>&1 &
viewer=$!
until curl -sf -o /dev/null http://127.0.0.1:9090/; do sleep 0.5; done
(cd "$work" && SHOT_LOG="$work/browser.log" node shot.js 'http://127.0.0.1:9090?url=rerun%2Bhttp%3A%2F%2Flocalhost%3A9876%2Frelay&renderer=webgl' \
  "$out" 40000 1920x1080 "$fraction")
echo "wrote $out"
