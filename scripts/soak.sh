#!/usr/bin/env bash
# A random-case soak (docs/robustness.md): scripts/soak.sh [--cases N] [--seed S] [--minutes M]
# [--jobs J] [--out DIR]; scripts/soak.sh --rerun DIR/failing/ID runs one saved case again.
# Needs a built build/scribesph (scripts/test.sh or scripts/demo.sh builds it).
cd "$(dirname "$0")/.." || exit 2
exec /usr/bin/python3 scripts/soak.py "$@"
