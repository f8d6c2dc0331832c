#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The Debian package on a machine that never saw the build: a new minimal Debian 12 root
# (debootstrap, from this machine's own apt mirror), `apt-get install ./tracking-workbench_*.deb`
# there (its Depends bring the libraries), then the installed programs: workbench-cli robots
# --json and workbench --screenshot under Xvfb. Needs root and the apt mirror; about 3 minutes, so it has
# its own ctest label (ctest -L package) and the default test run leaves it out.
#   fresh_root.sh BUILD_DIR        exit 77: skipped (not root, or no debootstrap to be had)
set -euo pipefail
build=$(realpath "$1")
[ "$(id -u)" = 0 ] || { echo "SKIP: needs root (debootstrap, chroot)"; exit 77; }
deb=$(ls "$build"/tracking-workbench_*.deb 2>/dev/null | head -1 || true)
if [ -z "$deb" ]; then
  (cd "$build" && cpack -G DEB > cpack.log) || { echo "cpack failed: $(tail -5 "$build/cpack.log")" >&2; exit 1; }
  deb=$(ls "$build"/tracking-workbench_*.deb | head -1)
fi
command -v debootstrap > /dev/null || DEBIAN_FRONTEND=noninteractive apt-get install -y -qq debootstrap > /dev/null ||
  { echo "SKIP: no debootstrap"; exit 77; }
mirror=$(awk '/^URIs:/{print $2; exit}' /etc/apt/sources.list.d/debian.sources 2>/dev/null || true)
[ -n "$mirror" ] || mirror=$(awk '/^deb /{print $2; exit}' /etc/apt/sources.list 2>/dev/null || true)
[ -n "$mirror" ] || { echo "SKIP: no apt mirror configured on this machine"; exit 77; }
root=$(mktemp -d /var/tmp/wb-package-root-XXXXXX)
cleanup() {
  for m in dev/pts dev proc; do umount -l "$root/$m" 2>/dev/null || true; done
  rm -rf "$root"
}
trap cleanup EXIT
echo "package test: $(basename "$deb") into a new Debian 12 root"
debootstrap --variant=minbase bookworm "$root" "$mirror" > "$root.debootstrap.log" 2>&1 ||
  { echo "debootstrap failed: $(tail -5 "$root.debootstrap.log")" >&2; rm -f "$root.debootstrap.log"; exit 1; }
rm -f "$root.debootstrap.log"
cp /etc/apt/sources.list.d/debian.sources "$root/etc/apt/sources.list.d/" 2>/dev/null && rm -f "$root/etc/apt/sources.list" || true
cp /etc/resolv.conf "$root/etc/resolv.conf"
mount -t proc proc "$root/proc"
mount --rbind /dev "$root/dev"
cp "$deb" "$root/tmp/"
in_root() { chroot "$root" /usr/bin/env -i HOME=/root PATH=/usr/sbin:/usr/bin:/sbin:/bin LANG=C.UTF-8 /bin/bash -c "$1"; }
in_root "apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends /tmp/$(basename "$deb") xvfb xauth > /tmp/apt.log 2>&1" ||
  { echo "apt-get install of the package failed:"; tail -20 "$root/tmp/apt.log"; exit 1; }
in_root "workbench-cli robots --json > /tmp/robots.json && grep -q '\"rv2f\"' /tmp/robots.json" ||
  { echo "workbench-cli robots failed in the new root" >&2; exit 1; }
in_root "cd /tmp && xvfb-run -a -s '-screen 0 1600x1000x24' workbench --screenshot /tmp/shot.png > shot.out 2> shot.err; grep -q saved shot.out && ! grep -q 'not started' shot.err" ||
  { echo "workbench --screenshot failed in the new root: $(cat "$root/tmp/shot.err")" >&2; exit 1; }
echo "package test: installed with its Depends and ran workbench-cli robots and workbench --screenshot"
