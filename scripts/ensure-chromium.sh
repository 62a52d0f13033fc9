#!/usr/bin/env bash
# Browser tests drive Debian's Chromium with Playwright. Install it when missing and we may;
# otherwise say how (the browser tests then skip, unless GUIDESIM_REQUIRE_BROWSER is set).
set -u
for exe in /usr/bin/chromium /usr/bin/chromium-browser; do
  [ -x "$exe" ] && exit 0
done
if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
  echo "installing Debian's chromium for the browser tests..."
  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null
  exit $?
fi
echo "no Chromium found: install Debian's 'chromium' package to run the browser tests" >&2
exit 0
