#!/usr/bin/env bash
# Proves that the README's two commands work on a Debian 12 machine where none of nbvsc's packages
# were installed before. It debootstraps a bare bookworm root (cached as a tarball), puts a clean
# clone of the committed HEAD into it, and runs, inside a chroot, from the clone's root:
#   (B) tests:    bash scripts/install-deps.sh && cmake --preset release && cmake --build --preset release
#                 && ctest --preset release
#   (A) main job: bash scripts/install-deps.sh && cmake --preset release && cmake --build --preset release
#                 && ./build/release/nbvsc run experiments/smoke.yaml -j 2 --out out/smoke
# Run as root on a Debian 12 host. See --help.
set -euo pipefail

readonly SUITE=bookworm
readonly CLONE_IN_CHROOT=/root/nbvsc
readonly RENDER_DIR=out/smoke
readonly RENDER_FILES=(manifest.json status.csv trials/scenario1_nbvsc_s0/views.csv
  trials/scenario1_nbvsc_s0/fruits.csv trials/scenario1_nbvsc_s0/shapes.csv
  trials/scenario1_nbvsc_s0/summary.json trials/scenario1_nbvsc_s0/tsdf_surface.ply
  trials/scenario3_rvp_vpd_s0/summary.json)
readonly MIN_FREE_GB=8   # chroot with all packages + build tree is ~4-5 GB

# The two README commands, split at their '&&' so each part gets its own exit code and duration.
# They run in this order, each part only if the one before it succeeded.
readonly CMD_B=(
  "bash scripts/install-deps.sh"
  "cmake --preset release"
  "cmake --build --preset release"
  "ctest --preset release"
)
readonly CMD_A=(
  "bash scripts/install-deps.sh"
  "cmake --preset release"
  "cmake --build --preset release"
  "./build/release/nbvsc run experiments/smoke.yaml -j 2 --out ${RENDER_DIR}"
)

readonly STEP_NAMES_B=(B1-install-deps B2-configure B3-build B4-ctest)
readonly STEP_NAMES_A=(A1-install-deps A2-configure A3-build A4-smoke)

SCRIPT_DIR=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
REPO_ROOT=""   # set in main, once git is sure to be there

# git on the host; safe.directory because root may run this in a checkout owned by someone else.
hostgit() { git -c safe.directory='*' "$@"; }

usage() {
  cat <<EOF
Usage: sudo bash scripts/check-fresh-debian.sh [options]

Builds a bare Debian 12 (${SUITE}, debootstrap --variant=minbase) root, copies a clean git clone of
this repository's committed HEAD (not the working tree) to ${CLONE_IN_CHROOT} inside it, and runs the
README's test command (B) and then its main job (A) there in a chroot, as root, non-interactively,
with no GPU and no display. All output is also written to the log file. Ends with a summary (each
step's exit code and duration, the ctest summary line, the trial outputs) and exits non-zero if any
step failed.

The pristine debootstrapped base is cached as a tarball and unpacked into a fresh root on each run;
a root in which the project's packages were installed is never reused. The chroot folder is removed
at the end (after unmounting everything) unless --keep-root is given. Needs ~${MIN_FREE_GB} GB free
and network access to a Debian mirror (the one this host's apt sources use).

Options (environment variable in brackets):
  --scratch DIR       folder for everything below            [FRESH_DEBIAN_SCRATCH, default /work/scratch]
  --root DIR          chroot folder (deleted and recreated)   [FRESH_DEBIAN_ROOT, default SCRATCH/fresh-debian]
  --log FILE          log file (overwritten)                  [FRESH_DEBIAN_LOG,  default SCRATCH/fresh-debian.log]
  --base FILE         cached base tarball                     [FRESH_DEBIAN_BASE,
                                                               default SCRATCH/fresh-debian-base-${SUITE}-ARCH.tar.gz]
  --out DIR           copy ${RENDER_DIR} here before the root is removed
                                                              [FRESH_DEBIAN_OUT,  default SCRATCH/fresh-debian-smoke]
  --mirror URL        Debian mirror                           [FRESH_DEBIAN_MIRROR, default: from this host's apt sources]
  --rebuild-base      debootstrap a new base even if the tarball exists
  --keep-root         leave the chroot folder (unmounted) for inspection
  --clean             only unmount and remove a leftover chroot folder, then exit
  -h, --help          this help

Examples:
  bash scripts/check-fresh-debian.sh                      # full check, ~15-30 min the first time
  nohup bash scripts/check-fresh-debian.sh >/dev/null 2>&1 &  tail -f /work/scratch/fresh-debian.log
  bash scripts/check-fresh-debian.sh --rebuild-base --keep-root
EOF
}

# ---------------------------------------------------------------------------------------------------
# Options
SCRATCH=${FRESH_DEBIAN_SCRATCH:-/work/scratch}
ROOT=${FRESH_DEBIAN_ROOT:-}
LOG=${FRESH_DEBIAN_LOG:-}
BASE=${FRESH_DEBIAN_BASE:-}
OUT_COPY=${FRESH_DEBIAN_OUT:-}
MIRROR=${FRESH_DEBIAN_MIRROR:-}
REBUILD_BASE=0
HEAD_SHA=""
SECURITY_MIRROR=""
RUN_COMPLETE=0
TEE_PID=""
KEEP_ROOT=0
CLEAN_ONLY=0

parse_args() {
  while [ $# -gt 0 ]; do
    case "$1" in
      --scratch) SCRATCH=${2:?--scratch needs a folder}; shift 2 ;;
      --root) ROOT=${2:?--root needs a folder}; shift 2 ;;
      --log) LOG=${2:?--log needs a file}; shift 2 ;;
      --base) BASE=${2:?--base needs a file}; shift 2 ;;
      --out) OUT_COPY=${2:?--out needs a folder}; shift 2 ;;
      --mirror) MIRROR=${2:?--mirror needs a URL}; shift 2 ;;
      --rebuild-base) REBUILD_BASE=1; shift ;;
      --keep-root) KEEP_ROOT=1; shift ;;
      --clean) CLEAN_ONLY=1; shift ;;
      -h|--help) usage; exit 0 ;;
      *) echo "check-fresh-debian: unknown option '$1' (see --help)" >&2; exit 2 ;;
    esac
  done
  ARCH=$(dpkg --print-architecture)
  ROOT=${ROOT:-$SCRATCH/fresh-debian}
  LOG=${LOG:-$SCRATCH/fresh-debian.log}
  BASE=${BASE:-$SCRATCH/fresh-debian-base-${SUITE}-${ARCH}.tar.gz}
  OUT_COPY=${OUT_COPY:-$SCRATCH/fresh-debian-smoke}
  # Canonical absolute path: the mount and process checks compare against it.
  ROOT=$(realpath -m "$ROOT")
  case "$ROOT" in
    /|/bin|/boot|/dev|/etc|/home|/lib*|/opt|/proc|/root|/run|/sbin|/sys|/tmp|/usr|/var|/work)
      echo "check-fresh-debian: refusing to use '$ROOT' as the chroot folder" >&2; exit 2 ;;
  esac
}

log() { printf '[check-fresh-debian %(%H:%M:%S)T] %s\n' -1 "$*"; }
die() { log "ERROR: $*"; exit 1; }

# ---------------------------------------------------------------------------------------------------
# Step bookkeeping: name, exit code, duration of everything that ran, for the summary.
STEP_NAMES=()
STEP_RCS=()
STEP_SECS=()
STEP_DIR=""       # per-step output copies (for grepping the ctest line etc.)
CHILD_PID=""      # process group of the chroot command now running, killed on interrupt
HOST_CHILD_PID="" # subshell of the host step now running, killed with its descendants on interrupt
LAST_RC=0         # exit code of the last step (the step runners themselves always return 0, so
                  # that set -e keeps working inside the steps: it is ignored in '&&' / 'if' contexts)

record_step() { STEP_NAMES+=("$1"); STEP_RCS+=("$2"); STEP_SECS+=("$3"); }

# Runs a host-side step (a function) with set -e in a background subshell (so that a signal to this
# script interrupts the wait at once); its exit code goes to LAST_RC.
run_host_step() {
  local name=$1; shift
  local t0=$SECONDS rc=0
  log "=== ${name}"
  set +e
  (set -e; "$@") &
  HOST_CHILD_PID=$!
  wait "$HOST_CHILD_PID"
  rc=$?
  HOST_CHILD_PID=""
  set -e
  LAST_RC=$rc
  record_step "$name" "$rc" $((SECONDS - t0))
  log "=== ${name}: exit ${rc} after $((SECONDS - t0)) s"
}

CHROOT_STEPS_RUN=0
# Runs one shell command inside the chroot from the clone's root, as a fresh root login shell with a
# minimal environment. It runs in its own session (setsid) in the background so that a signal to this
# script interrupts the wait at once and cleanup can kill the whole process group.
run_chroot_step() {
  local name=$1 cmd=$2
  local t0=$SECONDS rc=0
  local steplog="$STEP_DIR/$(( ${#STEP_NAMES[@]} + 1 )).log"
  log "=== ${name}: ${cmd}"
  set +e
  # shellcheck disable=SC2016  # expanded by the inner bash
  setsid -w bash -c 'set -o pipefail; "${@:2}" </dev/null 2>&1 | tee "$1"' _ "$steplog" \
    chroot "$ROOT" /usr/bin/env -i \
      HOME=/root USER=root LOGNAME=root SHELL=/bin/bash TERM=dumb LANG=C.UTF-8 \
      PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
      DEBIAN_FRONTEND=noninteractive \
      /bin/bash -lc "cd '${CLONE_IN_CHROOT}' && ${cmd}" &
  CHILD_PID=$!
  wait "$CHILD_PID"
  rc=$?
  CHILD_PID=""
  set -e
  LAST_RC=$rc
  CHROOT_STEPS_RUN=$((CHROOT_STEPS_RUN + 1))
  record_step "$name" "$rc" $((SECONDS - t0))
  log "=== ${name}: exit ${rc} after $((SECONDS - t0)) s"
}

# Output of the most recent step whose name starts with $1 (empty if none ran).
step_output() {
  local i
  for ((i = ${#STEP_NAMES[@]} - 1; i >= 0; i--)); do
    if [[ ${STEP_NAMES[$i]} == "$1"* ]]; then
      cat "$STEP_DIR/$((i + 1)).log" 2>/dev/null || true
      return 0
    fi
  done
}

# ---------------------------------------------------------------------------------------------------
# Mounts and cleanup

# Mount points at or below $ROOT, deepest first (/proc/mounts escapes blanks as octal, e.g. \040).
mounts_under_root() {
  local mp
  while read -r _ mp _; do
    mp=$(printf '%b' "$mp")
    if [[ $mp == "$ROOT" || $mp == "$ROOT"/* ]]; then echo "$mp"; fi
  done </proc/mounts | sort -r
}

# Kills a process and all its descendants (children first found via ps, by id).
kill_tree() {
  local pid=$1 child
  kill -STOP "$pid" 2>/dev/null || return 0
  for child in $(ps -o pid= --ppid "$pid"); do kill_tree "$child"; done
  kill -TERM "$pid" 2>/dev/null
  kill -CONT "$pid" 2>/dev/null
}

# Kills every process whose root directory is inside the chroot (started by this script's steps).
kill_chroot_processes() {
  local sig p r found=0
  for sig in TERM KILL; do
    found=0
    for p in /proc/[0-9]*; do
      r=$(readlink "$p/root" 2>/dev/null) || continue
      if [[ $r == "$ROOT" || $r == "$ROOT"/* ]]; then
        log "SIG$sig to pid ${p#/proc/} ($(cat "$p/comm" 2>/dev/null)), still running in the chroot"
        kill "-$sig" "${p#/proc/}" 2>/dev/null && found=1
      fi
    done
    [ "$found" -eq 1 ] || return 0
    sleep 2
  done
}

unmount_all() {
  local mp mps
  mapfile -t mps < <(mounts_under_root)
  for mp in "${mps[@]}"; do
    umount "$mp" 2>/dev/null || umount -l "$mp" 2>/dev/null || log "WARNING: could not unmount $mp"
  done
  # A second pass catches mounts that were stacked or only became free after the first one.
  mapfile -t mps < <(mounts_under_root)
  for mp in "${mps[@]}"; do
    umount -l "$mp" 2>/dev/null || true
  done
  if [ -n "$(mounts_under_root)" ]; then
    log "WARNING: still mounted under $ROOT:"; mounts_under_root
    return 1
  fi
}

# Deletes the chroot folder, but only when nothing is mounted inside (else rm would reach the host's
# /dev, /proc or /sys through the bind mounts); --one-file-system is a second guard.
remove_root() {
  [ -e "$ROOT" ] || return 0
  if [ -n "$(mounts_under_root)" ]; then
    log "WARNING: not removing $ROOT: something is still mounted in it"
    return 1
  fi
  rm -rf --one-file-system "$ROOT"
}

mount_chroot() {
  mkdir -p "$ROOT"/{proc,sys,dev,dev/pts,dev/shm}
  mount -t proc proc "$ROOT/proc"
  mount --bind /sys "$ROOT/sys"
  mount --bind /dev "$ROOT/dev"
  mount --bind /dev/pts "$ROOT/dev/pts"
  mount -t tmpfs -o mode=1777,nosuid,nodev tmpfs "$ROOT/dev/shm"
  mounts_under_root | sed 's/^/  mounted /'
}

CLEANED=0
cleanup() {
  local rc=$?
  [ "$CLEANED" -eq 0 ] || return 0
  CLEANED=1
  trap - INT TERM HUP
  set +e
  if [ -n "$CHILD_PID" ]; then
    log "killing the running chroot command (process group $CHILD_PID)"
    kill -TERM -- "-$CHILD_PID" 2>/dev/null
    sleep 2
    kill -KILL -- "-$CHILD_PID" 2>/dev/null
  fi
  if [ -n "$HOST_CHILD_PID" ]; then
    log "killing the running host step (pid $HOST_CHILD_PID and its descendants)"
    kill_tree "$HOST_CHILD_PID"
    sleep 2
  fi
  if [ -d "$ROOT" ]; then
    kill_chroot_processes
    unmount_all
    if [ "$KEEP_ROOT" -eq 1 ]; then
      log "keeping $ROOT (--keep-root); remove it with: bash $SCRIPT_DIR/$(basename "$0") --root $ROOT --clean"
    else
      log "removing $ROOT"
      remove_root
    fi
  fi
  rm -f "$BASE.tmp"
  [ -z "$STEP_DIR" ] || rm -rf "$STEP_DIR"
  if [ -n "$(mounts_under_root)" ]; then
    log "WARNING: mounts left under $ROOT"
    rc=1
  else
    log "nothing is mounted under $ROOT"
  fi
  log "exit code $rc; log: $LOG"
  # Let tee write the last lines before the script returns.
  exec 1>&- 2>&-
  [ -z "${TEE_PID:-}" ] || wait "$TEE_PID" 2>/dev/null
  exit "$rc"
}

on_signal() {
  log "interrupted by SIG$1"
  exit 130
}

# ---------------------------------------------------------------------------------------------------
# Host-side steps

host_prereqs() {
  [ "$(id -u)" -eq 0 ] || die "run as root (debootstrap, mount and chroot need it)"
  grep -q '^VERSION_CODENAME=bookworm' /etc/os-release || log "WARNING: host is not Debian 12; continuing"
  local missing=()
  command -v debootstrap >/dev/null || missing+=(debootstrap)
  command -v git >/dev/null || missing+=(git)
  if [ "${#missing[@]}" -gt 0 ]; then
    log "installing on the host: ${missing[*]}"
    DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${missing[@]}" ||
      { apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${missing[@]}"; }
  fi
  local avail_gb
  avail_gb=$(( $(df -P -k "$SCRATCH" | awk 'NR == 2 { print $4 }') / 1024 / 1024 ))
  log "free on $(df -P "$SCRATCH" | awk 'NR == 2 { print $6 }'): ${avail_gb} GB"
  [ "$avail_gb" -ge "$MIN_FREE_GB" ] || die "need at least ${MIN_FREE_GB} GB free in $SCRATCH"
}

# Finds this host's Debian mirrors with apt's own parser of /etc/apt/sources.list{,.d/*} (one-line
# and deb822 formats, only enabled entries). Sets MIRROR (if not given) and SECURITY_MIRROR.
find_mirrors() {
  local targets
  # shellcheck disable=SC2016  # apt's own $(FIELD) syntax
  targets=$(apt-get indextargets --no-release-info --format '$(TARGET_OF) $(RELEASE) $(REPO_URI)' | sort -u)
  if [ -z "$MIRROR" ]; then
    MIRROR=$(awk -v s="$SUITE" '$1 == "deb" && $2 == s { print $3; exit }' <<<"$targets")
    [ -n "$MIRROR" ] || die "no enabled 'deb ... ${SUITE}' entry in this host's apt sources; pass --mirror URL"
  fi
  SECURITY_MIRROR=$(awk -v s="$SUITE-security" '$1 == "deb" && $2 == s { print $3; exit }' <<<"$targets")
  MIRROR=${MIRROR%/}
  SECURITY_MIRROR=${SECURITY_MIRROR%/}
  case "$MIRROR" in
    http://*|https://*|file:/*) ;;
    *) die "debootstrap cannot use mirror '$MIRROR'; pass --mirror http://..." ;;
  esac
  log "mirror: $MIRROR${SECURITY_MIRROR:+ (security: $SECURITY_MIRROR)}"
}

# The pristine base: debootstrap into $ROOT and save it as the tarball, or unpack the tarball.
make_base() {
  [ ! -e "$ROOT" ] || die "$ROOT exists (internal error: it should have been removed)"
  if [ "$REBUILD_BASE" -eq 0 ] && [ -s "$BASE" ]; then
    log "unpacking cached base $BASE ($(du -h "$BASE" | cut -f1), from $(date -r "$BASE" '+%F %R'))"
    mkdir -p "$ROOT"
    tar -C "$ROOT" --numeric-owner -xpzf "$BASE"
    return 0
  fi
  local include=()
  # apt needs ca-certificates only for an https mirror; a bare install has none otherwise.
  [[ $MIRROR != https://* ]] || include=(--include=ca-certificates)
  log "debootstrap --variant=minbase ${include[*]:+${include[*]} }$SUITE $ROOT $MIRROR"
  debootstrap --variant=minbase "${include[@]}" "$SUITE" "$ROOT" "$MIRROR"
  [ -z "$(mounts_under_root)" ] || die "debootstrap left mounts under $ROOT"
  rm -rf "$ROOT"/var/cache/apt/archives/*.deb "$ROOT"/var/lib/apt/lists/*
  log "saving the base as $BASE"
  mkdir -p "$(dirname "$BASE")"
  tar -C "$ROOT" --numeric-owner -czpf "$BASE.tmp" .
  mv "$BASE.tmp" "$BASE"
  log "base tarball: $(du -h "$BASE" | cut -f1)"
}

# What a freshly installed bookworm has besides the base: the usual apt sources (release, updates,
# security) and a resolver. Also a policy-rc.d so that no package starts a daemon on the host.
configure_root() {
  rm -f "$ROOT/etc/apt/sources.list"
  {
    printf 'Types: deb\nURIs: %s\nSuites: %s %s-updates\nComponents: main\n' "$MIRROR" "$SUITE" "$SUITE"
    printf 'Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg\n'
    if [ -n "$SECURITY_MIRROR" ]; then
      printf '\nTypes: deb\nURIs: %s\nSuites: %s-security\nComponents: main\n' "$SECURITY_MIRROR" "$SUITE"
      printf 'Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg\n'
    fi
  } >"$ROOT/etc/apt/sources.list.d/debian.sources"
  sed 's/^/  sources: /' "$ROOT/etc/apt/sources.list.d/debian.sources"
  # Network-level apt settings of this host (proxy, date checks of a snapshot mirror), not packages.
  apt-config dump | grep -E '^Acquire::(https?::Proxy|Check-Valid-Until|Check-Date) ' \
    >"$ROOT/etc/apt/apt.conf.d/99host-network" || rm -f "$ROOT/etc/apt/apt.conf.d/99host-network"
  [ ! -e "$ROOT/etc/apt/apt.conf.d/99host-network" ] ||
    sed 's/^/  apt.conf from host: /' "$ROOT/etc/apt/apt.conf.d/99host-network"
  rm -f "$ROOT/etc/resolv.conf"
  cp -L /etc/resolv.conf "$ROOT/etc/resolv.conf"
  printf '#!/bin/sh\nexit 101\n' >"$ROOT/usr/sbin/policy-rc.d"
  chmod 755 "$ROOT/usr/sbin/policy-rc.d"
}

# A clean clone of the committed HEAD (uncommitted changes deliberately left out).
clone_repo() {
  local dest="$ROOT$CLONE_IN_CHROOT"
  log "cloning $REPO_ROOT at $(hostgit -C "$REPO_ROOT" log -1 --format='%h %s' "$HEAD_SHA")"
  if [ -n "$(hostgit -C "$REPO_ROOT" status --porcelain)" ]; then
    log "NOTE: the working tree has uncommitted or untracked changes; they are not part of this check"
  fi
  mkdir -p "$(dirname "$dest")"
  hostgit clone --quiet --no-hardlinks "$REPO_ROOT" "$dest"
  hostgit -C "$dest" checkout --quiet --detach "$HEAD_SHA"
  log "clone at $(hostgit -C "$dest" rev-parse --short HEAD), $(hostgit -C "$dest" ls-files | wc -l) files"
}

# ---------------------------------------------------------------------------------------------------
# Checks and summary

check_job_outputs() {
  local dir="$ROOT$CLONE_IN_CHROOT/$RENDER_DIR" f ok=0
  for f in "${RENDER_FILES[@]}"; do
    if [ ! -s "$dir/$f" ]; then
      echo "  MISSING $RENDER_DIR/$f"; ok=1
    elif [[ $f == *.png ]] && [ "$(head -c 4 "$dir/$f" | tail -c 3)" != PNG ]; then
      echo "  NOT A PNG $RENDER_DIR/$f"; ok=1
    elif [[ $f == *.ply ]] && [ "$(head -c 3 "$dir/$f")" != ply ]; then
      echo "  NOT A PLY $RENDER_DIR/$f"; ok=1
    elif [[ $f == *.json ]] && [ "$(head -c 1 "$dir/$f")" != "{" ]; then
      echo "  NOT JSON $RENDER_DIR/$f"; ok=1
    elif [[ $f == *.csv ]] && [ "$(wc -l < "$dir/$f")" -lt 2 ]; then
      echo "  NO ROWS $RENDER_DIR/$f"; ok=1
    else
      echo "  ok $RENDER_DIR/$f ($(du -h "$dir/$f" | cut -f1))"
    fi
  done
  if [ -d "$dir" ]; then
    rm -rf "$OUT_COPY" && mkdir -p "$OUT_COPY" && cp -r "$dir/." "$OUT_COPY/" &&
      echo "  copied to $OUT_COPY"
  fi
  return "$ok"
}

print_summary() {
  local i failed=0 line
  echo
  echo "==================== check-fresh-debian summary ===================="
  echo "commit:  ${HEAD_SHA:+$(hostgit -C "$REPO_ROOT" log -1 --format="%h %s" "$HEAD_SHA" | cut -c1-90)}"
  echo "mirror:  $MIRROR"
  printf '%-34s %5s %9s\n' step exit duration
  for i in "${!STEP_NAMES[@]}"; do
    printf '%-34s %5s %6d:%02d\n' "${STEP_NAMES[$i]}" "${STEP_RCS[$i]}" \
      $((STEP_SECS[i] / 60)) $((STEP_SECS[i] % 60))
    [ "${STEP_RCS[$i]}" -eq 0 ] || failed=1
  done
  printf '%-34s %5s %6d:%02d\n' total "" $((SECONDS / 60)) $((SECONDS % 60))
  line=$(step_output "B4-ctest" | grep -E "tests passed|No tests were found" | tail -1 || true)
  echo "ctest:   ${line:-(ctest did not run)}"
  line=$(step_output "A1-install-deps" | grep -E "^install-deps:" | tail -1 || true)
  echo "2nd install-deps: ${line:-(did not run)}"
  echo "main job outputs (${RENDER_DIR}):"
  if ! check_job_outputs; then failed=1; fi
  [ "$RUN_COMPLETE" -eq 1 ] || { echo "NOT ALL STEPS RAN"; failed=1; }
  if [ "$failed" -eq 0 ]; then echo "RESULT: PASS"; else echo "RESULT: FAIL"; fi
  echo "==================================================================="
  return "$failed"
}

# ---------------------------------------------------------------------------------------------------
main() {
  parse_args "$@"
  mkdir -p "$SCRATCH" "$(dirname "$LOG")"

  # One run per chroot folder at a time.
  exec 9>"$ROOT.lock"
  flock -n 9 || { echo "check-fresh-debian: another run is using $ROOT" >&2; exit 1; }

  # Everything from here on also goes to the log file (tee -i: survives Ctrl-C to write the cleanup).
  [ "$CLEAN_ONLY" -eq 1 ] || : >"$LOG"   # --clean appends to the last run's log
  exec > >(tee -ia "$LOG") 2>&1
  TEE_PID=$!
  trap cleanup EXIT
  trap 'on_signal INT' INT
  trap 'on_signal TERM' TERM
  trap 'on_signal HUP' HUP

  if [ "$CLEAN_ONLY" -eq 1 ]; then
    KEEP_ROOT=0
    log "--clean: unmounting and removing $ROOT"
    exit 0   # cleanup does the work
  fi

  STEP_DIR=$(mktemp -d)
  RUN_COMPLETE=0

  run_host_step "host prerequisites" host_prereqs
  [ "$LAST_RC" -eq 0 ] || { print_summary; exit 1; }
  REPO_ROOT=$(hostgit -C "$SCRIPT_DIR" rev-parse --show-toplevel)
  HEAD_SHA=$(hostgit -C "$REPO_ROOT" rev-parse HEAD)
  log "repository $REPO_ROOT at ${HEAD_SHA:0:12}, chroot $ROOT, log $LOG"
  find_mirrors   # in this shell: the steps below need MIRROR and SECURITY_MIRROR

  # A leftover root (e.g. from a killed run) may have had the packages installed: never reuse it.
  if [ -e "$ROOT" ]; then
    log "removing leftover $ROOT"
    kill_chroot_processes
    unmount_all || die "cannot unmount leftovers under $ROOT"
    remove_root
  fi

  local ok=1 step i
  for step in "base root:make_base" "configure root:configure_root" "clone HEAD:clone_repo" \
              "mount:mount_chroot"; do
    run_host_step "${step%%:*}" "${step#*:}"
    [ "$LAST_RC" -eq 0 ] || { ok=0; break; }
  done

  if [ "$ok" -eq 1 ]; then
    local b_last=""
    for i in "${!CMD_B[@]}"; do
      b_last=${STEP_NAMES_B[$i]}
      run_chroot_step "$b_last" "${CMD_B[$i]}"
      [ "$LAST_RC" -eq 0 ] || break
    done
    # (A) also runs when only ctest failed: it shows whether the main job itself works.
    if [ "$LAST_RC" -eq 0 ] || [ "$b_last" = B4-ctest ]; then
      for i in "${!CMD_A[@]}"; do
        run_chroot_step "${STEP_NAMES_A[$i]}" "${CMD_A[$i]}"
        [ "$LAST_RC" -eq 0 ] || break
      done
    fi
    [ "$CHROOT_STEPS_RUN" -ne $(( ${#CMD_B[@]} + ${#CMD_A[@]} )) ] || RUN_COMPLETE=1
    log "disk used by the chroot: $(du -sh --one-file-system "$ROOT" 2>/dev/null | cut -f1)"
  fi

  print_summary
}

main "$@"
