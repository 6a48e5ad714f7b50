#!/usr/bin/env bash
# The Pythons requires-python admits that this machine lacks (pyproject admits every Python
# from 3.11 on; the machine has Debian bookworm's 3.11 and pyenv's 3.11-3.13), from Debian's
# own archive (testing has 3.14 and 3.15), in a chroot, so that .ci/run tests them as it
# tests the machine's own (tools/other_versions.sh).
#
#   tools/debian_pythons.sh start ROOT      # debootstrap Debian testing into ROOT (new or
#                                           # empty), its python3.M for each admitted M the
#                                           # machine lacks, and mount what the tests need
#   tools/debian_pythons.sh list ROOT       # "X.Y.Z /usr/bin/python3.M" a line, oldest first
#   tools/debian_pythons.sh run ROOT CMD... # CMD in the chroot, in this directory, with
#                                           # this environment
#   tools/debian_pythons.sh stop ROOT       # unmount, then remove ROOT; refuses to remove
#                                           # it while anything is still mounted there
#
# Needs root, and Debian's archive (DEBIAN_MIRROR, default http://deb.debian.org/debian;
# DEBIAN_SUITE, default testing). Each python3.M comes with its venv module and headers, and
# gcc, for the packages that have no wheel for it yet; Chromium for the browser test. In the
# chroot the machine's paths are the same: this checkout, /tmp ($TMPDIR) and the lock's
# Python (sys.base_prefix, which .venv's interpreter is) are bind-mounted at their own paths,
# so the lock's tools run there and a result written in the chroot is where the machine
# expects it. The chroot trusts the certificate authorities this machine trusts (the
# registries' proxy may have its own).
set -euo pipefail
cd "$(dirname "$0")/.."

MIRROR=${DEBIAN_MIRROR:-http://deb.debian.org/debian}
SUITE=${DEBIAN_SUITE:-testing}
# apt in the chroot downloads as root: its user _apt cannot reach the lists there
APT="-o APT::Sandbox::User=root"

log() { echo "debian_pythons: $*" >&2; }
die() { log "$*"; exit 1; }

# ROOT, checked, absolute and resolved (set as a global: a failure inside $(...) would end
# only the subshell)
root_of() {
  [ -n "${1:-}" ] || die "usage: tools/debian_pythons.sh start|list|run|stop ROOT ..."
  case $1 in /*) ;; *) die "ROOT must be an absolute path, got $1" ;; esac
  ROOT=$(realpath -m "$1")
  [ "$ROOT" != / ] || die "ROOT must not be /"
}

# the mount points under ROOT, deepest first
mounts_under() {
  findmnt -rn -o TARGET | awk -v r="$1" 'index($0, r "/") == 1' | sort -r
}

bind() {  # bind SOURCE at the same path in ROOT
  local root=$1 src=$2
  mountpoint -q "$root$src" && return
  mkdir -p "$root$src"
  mount --bind "$src" "$root$src"
}

start() {
  local root=$1
  [ "$(id -u)" = 0 ] || die "needs root (debootstrap, chroot, mount)"
  command -v debootstrap >/dev/null || {
    log "installing debootstrap"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends debootstrap >/dev/null
  }
  if [ ! -x "$root/usr/bin/apt-get" ]; then
    [ -z "$(ls -A "$root" 2>/dev/null)" ] || die "$root is neither empty nor a chroot"
    log "debootstrap $SUITE into $root ($MIRROR)"
    debootstrap --variant=minbase --include=ca-certificates,gcc,g++,git \
      "$SUITE" "$root" "$MIRROR" >"$root.debootstrap.log" 2>&1 || {
      tail -n 20 "$root.debootstrap.log" >&2
      rm -f "$root.debootstrap.log"
      die "debootstrap $SUITE failed (its log's end above)"
    }
    rm -f "$root.debootstrap.log"
  fi
  # the chroot's / as a system's: a ROOT made by mktemp -d (0700) would keep every user but
  # root out of everything in it (tests/test_install.py runs the CLI as nobody)
  chmod 755 "$root"
  cp /etc/resolv.conf "$root/etc/resolv.conf"
  mountpoint -q "$root/proc" || mount -t proc proc "$root/proc"
  for d in /dev /sys; do  # slaves: an unmount in the chroot never reaches the machine's
    mountpoint -q "$root$d" || { mount --rbind "$d" "$root$d"; mount --make-rslave "$root$d"; }
  done
  bind "$root" /tmp
  local tmp
  tmp=$(realpath -m "${TMPDIR:-/tmp}")  # where mktemp puts what the chroot is to see
  case $tmp/ in /tmp/*) ;; *) bind "$root" "$tmp" ;; esac
  local here prefix
  here=$(pwd -P)
  case $here/ in /tmp/*) ;; *) bind "$root" "$here" ;; esac
  prefix=$(.venv/bin/python -c 'import sys; print(sys.base_prefix)')
  case $prefix/ in "$here"/*|/tmp/*) ;; *) bind "$root" "$prefix" ;; esac
  # the admitted minors the machine lacks that this suite has
  local want=() m
  # the archive is signed, and its signature is checked; a mirror that serves a snapshot
  # of it serves a Release file past its Valid-Until date, which apt then refuses
  chroot "$root" apt-get $APT -o Acquire::Check-Valid-Until=false update -qq
  for m in $(.venv/bin/python tools/pythons.py --missing-minors); do
    # by exact name (apt-cache show would take "python3.18" as a pattern)
    if chroot "$root" apt-cache pkgnames "python3.$m-venv" | grep -qx "python3.$m-venv"; then
      want+=("python3.$m" "python3.$m-venv" "python3.$m-dev")
    fi
  done
  if [ ${#want[@]} -gt 0 ]; then
    # and Chromium with its driver: the suite's browser test of the HTML report, which
    # must run under CI=true (as on the machine: .ci/run's system packages)
    want+=(chromium chromium-driver)
    log "installing ${want[*]}"
    chroot "$root" env DEBIAN_FRONTEND=noninteractive \
      apt-get $APT install -y -qq --no-install-recommends "${want[@]}" >/dev/null
  else
    log "Debian $SUITE has no admitted Python that this machine lacks"
  fi
  # last: apt's own certificate updates would rebuild the bundle without the machine's own
  cp /usr/local/share/ca-certificates/*.crt "$root/usr/local/share/ca-certificates/" 2>/dev/null || true
  chroot "$root" update-ca-certificates >/dev/null 2>&1
  cp -L /etc/ssl/certs/ca-certificates.crt "$root/etc/ssl/certs/ca-certificates.crt"
}

list() {
  local root=$1 p
  for p in "$root"/usr/bin/python3.*; do
    [[ $p =~ /python3\.[0-9]+$ ]] || continue
    echo "$(chroot "$root" "${p#"$root"}" -c 'import platform; print(platform.python_version())') ${p#"$root"}"
  done | sort -V
}

run() {
  local root=$1
  shift
  mountpoint -q "$root/proc" || die "$root is not started (tools/debian_pythons.sh start $root)"
  local here
  here=$(pwd -P)
  chroot "$root" /bin/bash -c 'cd "$1" && shift && exec "$@"' bash "$here" "$@"
}

stop() {
  local root=$1 m
  [ -e "$root" ] || return 0
  while read -r m; do
    # a mount still busy (a process left in the chroot) is detached lazily: gone from
    # ROOT at once, so the removal below cannot reach through it into the machine's files
    [ -n "$m" ] && { umount -R "$m" 2>/dev/null || umount -R -l "$m" 2>/dev/null || true; }
  done < <(mounts_under "$root")
  if [ -n "$(mounts_under "$root")" ]; then
    die "still mounted under $root, not removed: $(mounts_under "$root" | tr '\n' ' ')"
  fi
  rm -rf "$root"
}

cmd=${1:-}
shift || true
root_of "${1:-}"
shift || true
case $cmd in
  start) start "$ROOT" ;;
  list) list "$ROOT" ;;
  run) [ $# -gt 0 ] || die "run ROOT CMD..."; run "$ROOT" "$@" ;;
  stop) stop "$ROOT" ;;
  *) die "usage: tools/debian_pythons.sh start|list|run|stop ROOT ..." ;;
esac
