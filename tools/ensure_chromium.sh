#!/usr/bin/env bash
# Debian's Chromium for the report's browser test (python/tests/test_views.py). When Chromium cannot be installed
# here the test skips and says why, unless QUATDYN_REQUIRE_BROWSER=1 (CI): then this fails `make test` at once.
set -u
chromium=${QUATDYN_CHROMIUM:-/usr/bin/chromium}
[ -x "$chromium" ] && exit 0
fail() {
	if [ "${QUATDYN_REQUIRE_BROWSER:-}" = 1 ]; then
		echo "QUATDYN_REQUIRE_BROWSER=1: the browser test must run here" >&2
		exit 1
	fi
	exit 0
}
if [ "$(id -u)" != 0 ] || ! command -v apt-get >/dev/null 2>&1; then
	echo "browser test will be skipped: no $chromium, and installing Debian's chromium needs root and apt-get"
	fail
fi
log=${TMPDIR:-/tmp}/quatdyn-chromium-install.log
echo "installing Debian's chromium for the browser test (log: $log)"
export DEBIAN_FRONTEND=noninteractive
# the package lists on a fresh machine may be stale: refresh them only when the first try fails
if ! apt-get install -y -q --no-install-recommends chromium >"$log" 2>&1; then
	{ apt-get update -q && apt-get install -y -q --no-install-recommends chromium; } >>"$log" 2>&1 ||
		{ echo "could not install chromium (see $log): the browser test will be skipped"; fail; }
fi
exit 0
