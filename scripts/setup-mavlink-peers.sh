#!/usr/bin/env bash
# Creates .venv-mavlink/ with the MAVLink peers srdrone's tests fly against:
# pymavlink 2.4.50 and mavsdk 4.1.0 (which bundles its native library).
# Usage: scripts/setup-mavlink-peers.sh [VENV_DIR]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
venv="${1:-$root/.venv-mavlink}"
py="${PYTHON:-python3}"
if [ ! -x "$venv/bin/python" ]; then
  "$py" -m venv "$venv"
fi
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check \
  "pymavlink==2.4.50" "mavsdk==4.1.0"
"$venv/bin/python" - <<'PY'
import pymavlink, mavsdk
from pymavlink import mavutil
print("pymavlink", pymavlink.__version__ if hasattr(pymavlink, "__version__") else "?", "and mavsdk ready")
PY
