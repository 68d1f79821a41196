#!/usr/bin/env bash
# The browser tests: Mermaid output of every corpus document rendered by
# Mermaid in headless Chromium, and the HTML page opened, hovered, zoomed
# and screenshot. Installs what they need (Debian's chromium, the npm
# packages pinned in package-lock.json), then runs them.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
if ! command -v chromium >/dev/null 2>&1; then
  apt-get update -qq
  apt-get install -y -qq chromium >/dev/null
fi
(cd "$here" && npm ci --no-audit --no-fund --loglevel=error)
cd "$here/../../../.."
cargo test -p mtlx --test main export::browser -- --nocapture
