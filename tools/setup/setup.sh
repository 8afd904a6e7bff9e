#!/usr/bin/env bash
# setup.sh: installs the Debian packages in debian-packages.txt that are missing (idempotent).
#   setup.sh          report and install what is missing
#   setup.sh --auto   the same, silent when everything is present (used by make before building)
#   setup.sh --check  only report; exit 1 when something is missing
set -u
here=$(cd "$(dirname "$0")" && pwd)
mode=${1:-}
mapfile -t wanted < <(sed -e 's/#.*//' "$here/debian-packages.txt" | awk 'NF {print $1}')

missing=()
for pkg in "${wanted[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$pkg")
done

if [[ ${#missing[@]} -eq 0 ]]; then
  [[ "$mode" == "--auto" ]] || echo "setup: all ${#wanted[@]} Debian packages are installed"
  exit 0
fi
echo "setup: missing Debian packages: ${missing[*]}"
[[ "$mode" == "--check" ]] && exit 1

if [[ $(id -u) -eq 0 ]]; then
  sudo=()
elif command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
  sudo=(sudo -n)
else
  echo "setup: not root and no password-less sudo; install them as root with:" >&2
  echo "  apt-get install ${missing[*]}" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
echo "setup: installing with apt-get (this takes a few minutes on a fresh machine)"
if ! "${sudo[@]}" apt-get update -qq >/tmp/setup-apt-update.log 2>&1; then
  echo "setup: apt-get update failed:" >&2; tail -20 /tmp/setup-apt-update.log >&2; exit 1
fi
if ! "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" \
    >/tmp/setup-apt-install.log 2>&1; then
  echo "setup: apt-get install failed:" >&2; tail -20 /tmp/setup-apt-install.log >&2; exit 1
fi
echo "setup: installed ${missing[*]}"
