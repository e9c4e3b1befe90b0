#!/bin/sh
# usage: check_deb.sh BUILD_DIR
set -eu
build="$1"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$build"
cpack -G DEB -B "$work/out" >"$work/cpack.log" 2>&1 || { cat "$work/cpack.log"; exit 1; }
deb="$(ls "$work"/out/traverse_*_amd64.deb)"
contents="$(dpkg-deb -c "$deb")"
for f in ./usr/bin/traverse ./usr/share/applications/traverse.desktop \
         ./usr/share/icons/hicolor/scalable/apps/traverse.svg; do
  echo "$contents" | grep -q " $f\$" || { echo "missing in the .deb: $f"; exit 1; }
done
dpkg-deb -f "$deb" Depends | grep -q libvtk9 || { echo "Depends lacks VTK"; exit 1; }
dpkg-deb -x "$deb" "$work/root"
"$work/root/usr/bin/traverse" --version | grep -q "^traverse " || { echo "unpacked traverse does not run"; exit 1; }
grep -q "^Exec=traverse" "$work/root/usr/share/applications/traverse.desktop"
echo "package ok: $(basename "$deb") ($(du -h "$deb" | cut -f1))"
