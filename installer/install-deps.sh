#!/usr/bin/env bash
# Installs the Debian packages in installer/packages.txt that are not installed yet, then the
# npm packages in installer/npm-packages.txt (globally, with packages.txt's npm).
# Needs root (or sudo). Does nothing when everything is present.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
mapfile -t wanted < <(sed -e 's/#.*//' -e '/^[[:space:]]*$/d' "$here/packages.txt")
# Names that installed packages provide count as present: a machine with a newer nodejs that
# bundles npm (and conflicts with Debian's npm) must not have it swapped for Debian's.
provided=" $(dpkg-query -W -f='${db:Status-Status} ${Provides}\n' 2>/dev/null |
  sed -n 's/^installed //p' | tr ',' '\n' | sed -e 's/(.*)//' -e 's/[[:space:]]//g' |
  sed '/^$/d' | sort -u | tr '\n' ' ') "
missing=()
for p in "${wanted[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" && continue
  [[ "$provided" == *" $p "* ]] && continue
  missing+=("$p")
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

# Third-party readers from npm for the interop tests (loaders.gl, dxf-parser).
if ! command -v npm >/dev/null 2>&1; then
  echo "install-deps: npm is missing although packages.txt lists it; the npm reader tests" \
       "(loaders.gl, dxf-parser) will fail until it is installed" >&2
  exit 1
fi
mapfile -t npm_wanted < <(sed -e 's/#.*//' -e '/^[[:space:]]*$/d' "$here/npm-packages.txt")
root_g="$(npm root -g)"
npm_missing=()
for p in "${npm_wanted[@]}"; do
  name="${p%@*}"
  [ -d "$root_g/$name" ] || npm_missing+=("$p")
done
if [ ${#npm_missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#npm_wanted[@]} npm packages are present in $root_g"
else
  echo "install-deps: installing npm packages into $root_g: ${npm_missing[*]}"
  $sudo npm install -g --no-fund --no-audit "${npm_missing[@]}"
fi
