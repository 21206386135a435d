#!/usr/bin/env bash
# Builds the image rzero:0.1.0 without Docker Hub: a Debian bookworm base made from Debian's
# packages (mmdebstrap --variant=minbase, imported with podman as rzero-base:bookworm, made once)
# and selfplay, arena and play from a host build (Debian 12, so the same glibc).
#
#   deploy/image.sh [BIN_DIR]     (default: target/release; run from the repository root)
#
# Environment: RZERO_IMAGE (rzero:0.1.0), RZERO_BASE (localhost/rzero-base:bookworm),
# PODMAN_FLAGS (what podman needs on this machine, default "--runtime runc --ulimit
# nofile=1024:1024 --ulimit nproc=1000:1000"; set it empty where podman runs as installed).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
bin=${1:-target/release}
image=${RZERO_IMAGE:-rzero:0.1.0}
base=${RZERO_BASE:-localhost/rzero-base:bookworm}
flags=${PODMAN_FLAGS---runtime runc --ulimit nofile=1024:1024 --ulimit nproc=1000:1000}
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

if ! podman image exists "$base"; then
  # minbase with CA certificates (for https stores), tini (PID 1) and passwd (useradd);
  # no manuals, documentation or translations; without Perl, which only usrmerge needed
  # while the root was made (usr-is-merged stands in for it after).
  perl="libfile-find-rule-perl libnumber-compare-perl libtext-glob-perl perl libperl5.36 perl-modules-5.36"
  # shellcheck disable=SC2016 # $1 is the hook's, not ours
  mmdebstrap --variant=minbase --include=ca-certificates,tini,passwd,usr-is-merged \
    --dpkgopt='path-exclude=/usr/share/man/*' --dpkgopt='path-exclude=/usr/share/doc/*' \
    --dpkgopt='path-include=/usr/share/doc/*/copyright' \
    --dpkgopt='path-exclude=/usr/share/locale/*' --dpkgopt='path-exclude=/usr/share/info/*' \
    --customize-hook="chroot \"\$1\" dpkg --purge usrmerge $perl" \
    --customize-hook='rm -rf "$1"/var/cache/apt/* "$1"/var/lib/apt/lists/*' \
    bookworm "$scratch/rootfs.tar"
  podman import --change 'CMD ["/bin/bash"]' "$scratch/rootfs.tar" "$base"
  rm "$scratch/rootfs.tar"
fi
for b in selfplay arena play; do
  cp "$bin/$b" "$scratch/$b"
done
# shellcheck disable=SC2086
podman build $flags --network none -f "$here/Dockerfile.prebuilt" --build-arg "BASE=$base" -t "$image" "$scratch"
# shellcheck disable=SC2086
podman run $flags --network none --rm "$image" --version
podman image inspect --format '{{.Size}}' "$image" | awk '{printf "image size: %.0f MB\n", $1 / 1e6}'
