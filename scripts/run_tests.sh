#!/usr/bin/env bash
# Set up everything if needed (scripts/bootstrap.sh), then run the whole test
# suite with pytest on two workers (pytest-xdist; MARINE_TEST_WORKERS=N for
# another count, 0 for one process; tests marked with one xdist_group run on
# one worker, one after another). Exit status is pytest's (5, "no tests
# collected", fails).
#
#   scripts/run_tests.sh [PYTEST ARGS...]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
scripts/bootstrap.sh
# The colcon setup scripts read unset variables: source them without `set -u`.
set +u
# shellcheck source=/dev/null
source scripts/env.sh
set -u
set +e
python -m pytest -n "${MARINE_TEST_WORKERS:-2}" --dist loadgroup "$@"
status=$?
set -e
if [[ $status -eq 5 ]]; then
  echo "run_tests: pytest collected no tests" >&2
fi
exit $status
