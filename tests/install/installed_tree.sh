#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# An installed tree runs on its own. `cmake --install` into a temporary prefix, check the
# layout, validate the desktop entry and the AppStream metainfo, then run the installed
# programs with the source and build trees hidden (an empty tmpfs mounted over each, in a
# private mount namespace): workbench-cli robots, fk and vision synth + detect with the
# default rig, and workbench --screenshot with the synthetic cameras.
#   installed_tree.sh BUILD_DIR SOURCE_DIR        exit 77: skipped (no mount namespaces)
set -euo pipefail
build=$(realpath "$1")
src=$(realpath "$2")
work=$(mktemp -d /tmp/wb-installed-XXXXXX)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
fail() { echo "installed tree: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$prefix" > "$work/install.log" || fail "cmake --install failed: $(tail -5 "$work/install.log")"
for f in bin/workbench bin/workbench-cli bin/melfa-sim \
         share/tracking-workbench/robots/rv2f.json share/tracking-workbench/presets/rv2f-line.json \
         share/tracking-workbench/cameras/rv2f-above.yaml share/tracking-workbench/io/melfa-sim.json \
         share/applications/tracking-workbench.desktop share/icons/hicolor/scalable/apps/tracking-workbench.svg \
         share/icons/hicolor/48x48/apps/tracking-workbench.png \
         share/metainfo/io.github.trackingworkbench.TrackingWorkbench.metainfo.xml \
         share/man/man1/workbench.1 share/man/man1/workbench-cli.1 share/man/man1/melfa-sim.1 \
         share/doc/tracking-workbench/README.md share/doc/tracking-workbench/LICENSE \
         share/doc/tracking-workbench/THIRD-PARTY.md share/doc/tracking-workbench/docs/ARCHITECTURE.md; do
  [ -e "$prefix/$f" ] || fail "missing $f"
done
plugins=("$prefix"/lib/*/tracking-workbench/plugins/libwb_camera_synthetic.so)
[ -e "${plugins[0]}" ] || fail "missing lib/<arch>/tracking-workbench/plugins/libwb_camera_synthetic.so"
desktop-file-validate "$prefix/share/applications/tracking-workbench.desktop" || fail "desktop entry invalid"
appstreamcli validate --no-net "$prefix/share/metainfo/io.github.trackingworkbench.TrackingWorkbench.metainfo.xml" \
  || fail "AppStream metainfo invalid"
grep -q "workbench-cli" "$prefix/share/man/man1/workbench-cli.1" || fail "man page without its program"

if ! unshare -m true 2>/dev/null; then
  echo "SKIP: no private mount namespaces here (unshare -m); the layout checks passed"
  exit 77
fi
cat > "$work/inside.sh" <<INSIDE
set -euo pipefail
mount -t tmpfs none "$src"
case "$build" in "$src"/*) ;; *) mount -t tmpfs none "$build" ;; esac
[ -z "\$(ls -A "$src")" ] || { echo "the source tree is still visible" >&2; exit 1; }
cd "$work"
export HOME="$work/home" XDG_CONFIG_HOME="$work/home/.config"
mkdir -p "\$HOME"
unset WB_ROBOT_PATH WB_PRESET_PATH WB_CAMERA_PATH WB_IO_PATH WB_PLUGIN_PATH XDG_DATA_HOME
# A user's own robot, beside the shipped ones.
mkdir -p "\$HOME/.local/share/tracking-workbench/robots"
sed 's/"name": *"rv2f"/"name": "myarm"/' "$prefix/share/tracking-workbench/robots/rv2f.json" \
  > "\$HOME/.local/share/tracking-workbench/robots/myarm.json"
"$prefix/bin/workbench-cli" robots --json > robots.json
grep -q '"rv2f"' robots.json || { echo "robots: no rv2f" >&2; exit 1; }
grep -q '"myarm"' robots.json || { echo "robots: the user's own robot is not listed" >&2; exit 1; }
"$prefix/bin/workbench-cli" fk --robot myarm --q 0,0,1.5708,0,1.5708,0 --json > /dev/null || { echo "fk: the user's robot does not load" >&2; exit 1; }
"$prefix/bin/workbench-cli" fk --robot rv2f --q 0,0,1.5708,0,1.5708,0 --json > fk.json
grep -q '"position"' fk.json || { echo "fk: no position" >&2; exit 1; }
cat > scene.json <<'SCENE'
{"q": [0.4, 0, 1.5708, 0, 1.5708, 0], "spheres": [{"centre": [0.35, -0.3, 0.04], "radius": 0.04}]}
SCENE
"$prefix/bin/workbench-cli" vision synth --scene scene.json --out img > synth.txt
bg=\$(ls img/*-background.png | paste -sd, -)
fr=\$(ls img/*-frame.png | paste -sd, -)
"$prefix/bin/workbench-cli" vision detect --background "\$bg" --frames "\$fr" --q 0.4,0,1.5708,0,1.5708,0 --json > detect.json
tr -d " \n" < detect.json | grep -q '"obstacles":\[{' || { echo "vision detect found nothing: \$(cat detect.json)" >&2; exit 1; }
xvfb-run -a -s "-screen 0 1600x1000x24" "$prefix/bin/workbench" --screenshot shot.png > shot.out 2> shot.err || \
  { echo "workbench failed: \$(cat shot.err)" >&2; exit 1; }
grep -q "saved" shot.out || { echo "workbench saved no screenshot: \$(cat shot.err)" >&2; exit 1; }
if grep -q "not started\|cannot load" shot.err; then echo "workbench: \$(cat shot.err)" >&2; exit 1; fi
[ -s shot.png ] || { echo "empty screenshot" >&2; exit 1; }
echo "installed tree ran with the source and build trees hidden"
INSIDE
unshare -m bash "$work/inside.sh"
