#!/usr/bin/env bash
# Installs everything the project needs on a fresh Debian machine: system packages, then a
# virtual environment in .venv with the project and its test tools. Safe to run again.
set -euo pipefail
cd "$(dirname "$0")/.."

SYSTEM_PACKAGES=(libusb-1.0-0 liburdfdom-tools libgl1 libgomp1)
missing=()
for pkg in "${SYSTEM_PACKAGES[@]}"; do
  dpkg -s "$pkg" >/dev/null 2>&1 || missing+=("$pkg")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  echo "installing system packages: ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
fi

PYTHON="${PYTHON:-python3}"
if [ ! -x .venv/bin/python ]; then
  "$PYTHON" -m venv .venv
fi
echo "updating pip in .venv"
.venv/bin/python -m pip install -q --upgrade pip
echo "installing the project and its Python packages into .venv (extras: dev,llm${EXTRAS:+,$EXTRAS}; a few minutes on a fresh machine)"
# the build backend warns about flat-layout editable installs on every run; nothing to act on
PYTHONWARNINGS=ignore .venv/bin/python -m pip install -q --progress-bar off -e ".[dev,llm${EXTRAS:+,$EXTRAS}]"
echo "ready: .venv/bin/testbench --version -> $(.venv/bin/testbench --version)"
