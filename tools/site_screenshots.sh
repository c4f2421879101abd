#!/usr/bin/env bash
# Look at the built site in a real browser: serve site/ and screenshot its key pages with headless
# Chromium (Debian's `chromium`; root installs it when missing), into OUT (default outputs/site_shots).
#   make docs && bash tools/site_screenshots.sh [OUT]
set -euo pipefail
out=${1:-outputs/site_shots}; port=${PORT:-8765}
[ -f site/index.html ] || { echo "error: no site/index.html: run make docs first" >&2; exit 2; }
command -v chromium > /dev/null || { [ "$(id -u)" = 0 ] && apt-get install -y -q chromium > /dev/null; } \
  || { echo "error: chromium is not installed and cannot be (not root)" >&2; exit 3; }
mkdir -p "$out"
python3 -m http.server "$port" --directory site > /dev/null 2>&1 & server=$!
trap 'kill $server' EXIT
sleep 1
for page in "" getting-started/ tutorials/figures/ reference/config/ results/zoo/ beyond/; do
  name=$(echo "${page:-home}" | tr -d '/' )
  chromium --headless --no-sandbox --disable-gpu --hide-scrollbars --window-size=1600,1000 \
    --screenshot="$out/$name.png" "http://localhost:$port/$page" > /dev/null 2>&1
  echo "$out/$name.png"
done
