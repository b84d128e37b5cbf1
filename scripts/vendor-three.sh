#!/usr/bin/env bash
# Rebuilds crates/chaingrasp-cli/assets/three/three.min.js, the part of three.js that the spatial
# page (`--html` on a spatial model) uses, from npm at exact versions: installs three and esbuild
# in a temporary folder, bundles an entry that exports only the names the page uses (and
# OrbitControls) as one minified IIFE that sets the global `THREE`, and copies three's LICENSE
# beside it. The binary embeds the file, so the page needs no network when it is viewed.
#
#   scripts/vendor-three.sh          rewrite the vendored file and its LICENSE
#   scripts/vendor-three.sh --check  rebuild in the temporary folder and compare byte for byte
#                                    with the committed files (exit 1 when they differ)
#
# Needs node and npm (the npm registry). Change THREE_VERSION, or the names in the entry when the
# page (crates/chaingrasp-cli/assets/page3d/page3d.js) uses others, and run it again.
set -euo pipefail
cd "$(dirname "$0")/.."

THREE_VERSION=0.187.0
ESBUILD_VERSION=0.28.2
out=crates/chaingrasp-cli/assets/three
check=false
case "${1:-}" in
  --check) check=true ;;
  "") ;;
  *) echo "vendor-three: unknown argument '$1' (only --check)" >&2; exit 2 ;;
esac

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat >"$work/package.json" <<JSON
{
  "name": "chaingrasp-vendor-three",
  "private": true,
  "dependencies": {
    "three": "$THREE_VERSION",
    "esbuild": "$ESBUILD_VERSION"
  }
}
JSON
# The names the page uses, and no others, so that the bundle leaves the rest of three out.
cat >"$work/entry.js" <<'JS'
export {
  AmbientLight,
  ArrowHelper,
  Box3,
  BufferGeometry,
  Color,
  DirectionalLight,
  DoubleSide,
  EdgesGeometry,
  Float32BufferAttribute,
  Group,
  Line,
  LineBasicMaterial,
  LineDashedMaterial,
  LineSegments,
  Mesh,
  MeshBasicMaterial,
  MeshLambertMaterial,
  PerspectiveCamera,
  Points,
  PointsMaterial,
  Scene,
  SphereGeometry,
  Vector3,
  WebGLRenderer,
} from "three";
export { OrbitControls } from "three/examples/jsm/controls/OrbitControls.js";
JS
(cd "$work" && npm install --silent --no-audit --no-fund --save-exact >/dev/null)
installed=$(node -p "require('$work/node_modules/three/package.json').version")
if [ "$installed" != "$THREE_VERSION" ]; then
  echo "vendor-three: npm installed three $installed, not $THREE_VERSION" >&2
  exit 1
fi
"$work/node_modules/.bin/esbuild" "$work/entry.js" --bundle --minify --format=iife \
  --global-name=THREE --target=es2020 --log-level=warning --outfile="$work/three.min.js"
cp "$work/node_modules/three/LICENSE" "$work/LICENSE"

if $check; then
  status=0
  for f in three.min.js LICENSE; do
    if cmp -s "$work/$f" "$out/$f"; then
      echo "vendor-three: $out/$f is the build of three $THREE_VERSION, byte for byte"
    else
      echo "vendor-three: $out/$f differs from the build of three $THREE_VERSION" >&2
      status=1
    fi
  done
  exit "$status"
fi
mkdir -p "$out"
cp "$work/three.min.js" "$work/LICENSE" "$out/"
echo "vendor-three: wrote $out/three.min.js ($(wc -c <"$out/three.min.js") bytes) and $out/LICENSE, three $THREE_VERSION"
