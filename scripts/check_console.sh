#!/usr/bin/env bash
# The console page in a real browser: headless Chromium (Debian's chromium and
# chromium-driver) driven by Selenium, on a real-time run with --pilot
# (test/test_console_browser.py, pytest -m browser).
#
#   scripts/check_console.sh [PYTEST ARGS...]
#
# Installs what is missing: the two Debian packages with apt-get (root only;
# otherwise it says what to install and stops), Selenium into .venv
# (requirements-console.txt), and the workspace (scripts/bootstrap.sh).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
missing=()
command -v chromium >/dev/null 2>&1 || missing+=(chromium)
command -v chromedriver >/dev/null 2>&1 || missing+=(chromium-driver)
if ((${#missing[@]})); then
  if [[ "$(id -u)" -ne 0 ]]; then
    echo "check_console: needs ${missing[*]}: sudo apt-get install ${missing[*]}" >&2
    exit 1
  fi
  echo "check_console: installing ${missing[*]}"
  apt-get update -q >/dev/null
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q "${missing[@]}" >/dev/null
fi
scripts/bootstrap.sh
if ! .venv/bin/python -c 'import selenium' >/dev/null 2>&1; then
  echo "check_console: installing Selenium into .venv"
  .venv/bin/python -m pip install --disable-pip-version-check -q -r requirements-console.txt -c constraints.txt
fi
set +u
# shellcheck source=/dev/null
source scripts/env.sh
set -u
exec python -m pytest -m browser test/test_console_browser.py "$@"
