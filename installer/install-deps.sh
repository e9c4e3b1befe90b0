#!/usr/bin/env bash
# Installs the Debian packages in installer/packages.txt that are not installed yet.
# Needs root (or sudo). Does nothing when everything is present.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
mapfile -t wanted < <(sed -e 's/#.*//' -e '/^[[:space:]]*$/d' "$here/packages.txt")
missing=()
for p in "${wanted[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#wanted[@]} Debian packages are present"
else
  echo "install-deps: installing ${#missing[@]} Debian packages: ${missing[*]}"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# Third-party readers from npm for the interop tests (skipped, with a note, without npm).
if command -v npm >/dev/null 2>&1; then
  mapfile -t npm_wanted < <(sed -e 's/#.*//' -e '/^[[:space:]]*$/d' "$here/npm-packages.txt")
  root_g="$(npm root -g)"
  npm_missing=()
  for p in "${npm_wanted[@]}"; do
    name="${p%@*}"
    [ -d "$root_g/$name" ] || npm_missing+=("$p")
  done
  if [ ${#npm_missing[@]} -gt 0 ]; then
    echo "install-deps: installing npm packages: ${npm_missing[*]}"
    $sudo npm install -g --no-fund --no-audit "${npm_missing[@]}"
  fi
else
  echo "install-deps: npm not found; the loaders.gl interop tests will be skipped"
fi
