#!/usr/bin/env bash
# Fetches the real kitchenware meshes of scenarios/objects/real/ from Debian's archive into
# scenarios/meshes/ (ignored by git): each package is downloaded with apt-get download and only
# the mesh and its copyright file are unpacked, so no game or tool is installed. Idempotent.
# Usage: tools/fetch_meshes.sh
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
dest="$root/scenarios/meshes"
# package | path of the mesh inside it
meshes=(
  "morse-simulator-data|usr/share/morse/data/props/kitchen_objects.blend"
  "lazpaint-qt5|usr/share/lazpaint/models/greek_vase.obj"
  "assimp-testmodels|usr/share/assimp/models/SMD/holy_grailref.smd"
  "tachyon-doc|usr/share/doc/tachyon/examples/scenes/goblet.ac"
  "bouncy|usr/share/games/bouncy/data/bucket.obj"
  "minetest-mod-homedecor|usr/share/games/minetest/mods/homedecor/homedecor_3d_extras/models/homedecor_3d_vessels_drink.obj"
  "minetest-mod-homedecor|usr/share/games/minetest/mods/homedecor/homedecor_kitchen/models/homedecor_copper_pans.obj"
)
sudo=""
[ "$(id -u)" -ne 0 ] && sudo="sudo"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
updated=0
for entry in "${meshes[@]}"; do
  package="${entry%%|*}"
  path="${entry#*|}"
  target="$dest/$package/$(basename "$path")"
  [ -f "$target" ] && continue
  mkdir -p "$dest/$package"
  if ! ls "$work/$package"_*.deb >/dev/null 2>&1; then
    echo "sagat fetch_meshes: downloading $package" >&2
    if ! (cd "$work" && apt-get download -q "$package" >/dev/null 2>&1); then
      if [ "$updated" -eq 0 ]; then
        $sudo apt-get update -q >/dev/null
        updated=1
      fi
      (cd "$work" && apt-get download -q "$package" >/dev/null)
    fi
  fi
  deb="$(ls "$work/$package"_*.deb | head -n 1)"
  dpkg-deb --fsys-tarfile "$deb" |
    tar -x -C "$work" "./$path" "./usr/share/doc/$package/copyright" 2>/dev/null || true
  if [ ! -f "$work/$path" ]; then
    echo "sagat fetch_meshes: $package has no $path" >&2
    exit 1
  fi
  cp "$work/$path" "$target.partial" && mv "$target.partial" "$target"
  [ -f "$work/usr/share/doc/$package/copyright" ] &&
    cp "$work/usr/share/doc/$package/copyright" "$dest/$package/copyright"
done
