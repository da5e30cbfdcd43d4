#!/usr/bin/env bash
# Build the service image without a Docker engine: buildah with chroot isolation and vfs
# storage, on a local Debian base made by debootstrap (no image registry is needed; Debian's
# package mirror and PyPI are).
# Usage: deploy/build-image.sh            -> image localhost/stairs:latest (as root: buildah's chroot
#        isolation and vfs storage need it)
# Env: IMAGE (tag), STAIRS_BASE_DIR (where the debootstrap root is kept, default /var/tmp/stairs-base),
#      DEBIAN_MIRROR (default http://deb.debian.org/debian)
set -euo pipefail
if [ "$(id -u)" -ne 0 ]; then
  echo "deploy/build-image.sh: run as root (buildah chroot isolation, debootstrap, apt-get)" >&2
  exit 1
fi
repo=$(cd "$(dirname "$0")/.." && pwd)
image=${IMAGE:-localhost/stairs:latest}
base_dir=${STAIRS_BASE_DIR:-/var/tmp/stairs-base}
mirror=${DEBIAN_MIRROR:-http://deb.debian.org/debian}
base_image=localhost/stairs-base:bookworm
bah=(buildah --storage-driver vfs)

if ! command -v buildah >/dev/null || ! command -v debootstrap >/dev/null; then
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq buildah debootstrap
fi

if [ ! -x "$base_dir/rootfs/usr/bin/python3" ]; then
  rm -rf "$base_dir/rootfs"
  mkdir -p "$base_dir"
  debootstrap --variant=minbase --include=python3,python3-venv,ca-certificates,tini bookworm "$base_dir/rootfs" "$mirror"
fi

if [ -z "$("${bah[@]}" images --quiet "$base_image" 2>/dev/null)" ]; then
  ctr=$("${bah[@]}" from scratch)
  "${bah[@]}" copy "$ctr" "$base_dir/rootfs" /
  "${bah[@]}" commit --quiet "$ctr" "$base_image"
  "${bah[@]}" rm "$ctr" >/dev/null
fi

# Where this machine's pip trusts an extra CA (a TLS-intercepting proxy), the build trusts it too.
extra=()
if [ -n "${PIP_CERT:-}" ] && [ -f "$PIP_CERT" ]; then
  extra=(--volume "$PIP_CERT:/run/host-ca.crt:ro" --build-arg PIP_CERT=/run/host-ca.crt)
fi
"${bah[@]}" bud --isolation chroot --format docker --layers=false --build-arg "BASE_IMAGE=$base_image" "${extra[@]}" \
  -f "$repo/deploy/Dockerfile" -t "$image" "$repo"
# Rebuilding a tag leaves the previous image untagged (8 GB each with vfs): remove those.
"${bah[@]}" rmi --prune >/dev/null 2>&1 || true
echo "built $image"
