#!/usr/bin/env bash
# Regenerate constraints.txt: the exact version of every package `pip install ".[test]"`
# installs in a fresh virtual environment (what CI installs with, .ci/run's PIP_CONSTRAINT).
#
#     tools/lock.sh          # then review and commit the change to constraints.txt
#
# Run it after changing the dependencies in pyproject.toml, or to move CI to newer releases.
set -euo pipefail
cd "$(dirname "$0")/.."
venv=$(mktemp -d)
trap 'rm -rf "$venv"' EXIT
python3 -m venv "$venv"
"$venv/bin/pip" install --quiet --upgrade pip
"$venv/bin/pip" install --quiet ".[test]"
{
  echo "# The exact versions CI installs (.ci/run sets PIP_CONSTRAINT to this file):"
  echo "# every package of pip install \".[test]\" in a fresh venv, $("$venv/bin/python" --version)."
  echo "# Regenerate with tools/lock.sh; do not edit by hand."
  "$venv/bin/pip" freeze --exclude shepherd-gp
} >constraints.txt
echo "constraints.txt: $(grep -vc '^#' constraints.txt) packages"
