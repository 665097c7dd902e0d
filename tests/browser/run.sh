#!/bin/sh
# ctest entry for the browser test: skips (exit 77) with a message when
# Chromium, node or the npm packages (.ci/install-deps) are missing.
#   run.sh SHADELAB_BINARY SCREENSHOT.png
set -u
here="$(cd "$(dirname "$0")" && pwd)"
chromium="${SHADELAB_CHROMIUM:-/usr/bin/chromium}"
if [ ! -x "$chromium" ]; then echo "SKIPPED: $chromium not found (apt install chromium, or .ci/install-deps)"; exit 77; fi
if ! command -v node >/dev/null 2>&1; then echo "SKIPPED: node not found (.ci/install-deps)"; exit 77; fi
if [ ! -d "$here/node_modules/puppeteer-core" ]; then echo "SKIPPED: puppeteer-core not installed in tests/browser (.ci/install-deps runs npm ci)"; exit 77; fi
exec node "$here/serve_page.test.js" "$@"
