#!/usr/bin/env bash
# Makes the local Debian base image of the CI container build (no registry can be pulled
# from): debootstrap of Debian bookworm (minbase) into a folder, packed into a tarball and
# `docker import`ed as $BASE_TAG. Both are cached: an existing image is kept, an existing
# tarball is imported again without a new debootstrap.
#   tests/docker/make_base.sh [TAG]      (default ornithopter/debian:bookworm)
# Cache folder: $ORNITHOPTER_CACHE (default ~/.cache/ornithopter). Needs root (debootstrap).
set -euo pipefail
tag=${1:-ornithopter/debian:bookworm}
cache=${ORNITHOPTER_CACHE:-$HOME/.cache/ornithopter}
tarball="$cache/debian-bookworm-minbase.tar"
mirror=${DEBIAN_MIRROR:-http://deb.debian.org/debian}

if docker image inspect "$tag" >/dev/null 2>&1; then
  echo "base image $tag present (cached)"
  exit 0
fi
mkdir -p "$cache"
if [ ! -s "$tarball" ]; then
  root=$(mktemp -d "$cache/rootfs.XXXXXX")
  trap 'rm -rf "$root"' EXIT
  echo "debootstrap bookworm (minbase) into $root"
  # ca-certificates: TLS to the package registries from inside the image.
  debootstrap --variant=minbase --include=ca-certificates bookworm "$root" "$mirror" \
    > "$cache/debootstrap.log" 2>&1 || { tail -30 "$cache/debootstrap.log" >&2; exit 1; }
  # Same apt sources as the official debian:bookworm image (security updates included);
  # no apt lists or caches in the image.
  cat > "$root/etc/apt/sources.list" <<SOURCES
deb $mirror bookworm main
deb $mirror bookworm-updates main
deb http://deb.debian.org/debian-security bookworm-security main
SOURCES
  rm -rf "$root"/var/lib/apt/lists/* "$root"/var/cache/apt/archives/*.deb
  tar -C "$root" --numeric-owner -cf "$tarball.part" .
  mv "$tarball.part" "$tarball"
fi
echo "docker import $tarball as $tag"
docker import --change 'CMD ["/bin/bash"]' --change 'ENV LANG=C.UTF-8' "$tarball" "$tag" >/dev/null
