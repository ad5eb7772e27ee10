#!/usr/bin/env bash
# Run a command on a machine where SLURM's commands seem absent (issue 19):
#
#   .ci/hide_slurm.sh CMD [ARG...]        e.g. .ci/hide_slurm.sh python -m pytest
#
# The tests of the SLURM profile must pass without SLURM, but some build their own PATH
# from /usr/bin, so a PATH without SLURM is not enough where SLURM is installed (as on
# a machine where .ci/slurm.sh once ran). This runs CMD in a private mount namespace
# (unshare -m, as root) in which every SLURM command found on PATH or in the usual
# directories has /dev/null bind-mounted over it: not executable, so `which`,
# shutil.which and `test -x` find nothing (running one fails: Permission denied), for CMD and everything it starts. Outside the
# namespace nothing changes, and the mounts vanish with it.
# Where nothing needs hiding it runs CMD as is. Where it cannot hide (not root, no
# unshare, or mounting not allowed) it says so and runs CMD as is, except under CI=true,
# where that is a failure (exit 1): CI must show the suite passes without SLURM.
# Exit status: CMD's.
set -euo pipefail
[ "$#" -gt 0 ] || { echo "usage: $0 CMD [ARG...]" >&2; exit 2; }

# SLURM's commands and daemons
NAMES="sacct sacctmgr salloc sattach sbatch sbcast scancel scontrol scrontab sdiag
  sh5util sinfo sprio squeue sreport srun sshare sstat strigger sview
  slurmctld slurmd slurmdbd slurmrestd slurmstepd"

# the files to hide: each SLURM command on PATH and in the usual directories, once
# (resolved: /bin/sinfo and /usr/bin/sinfo are one file where /bin -> /usr/bin). A
# hidden one is /dev/null (a character device without x bits), which is not listed.
slurm_files() {  # the SLURM commands that can be run, one line each
  local dir name
  IFS=: read -r -a path_dirs <<<"${PATH:-}"
  for dir in "${path_dirs[@]}" /usr/bin /usr/local/bin /usr/sbin /usr/local/sbin /bin /sbin; do
    [ -n "$dir" ] && [ -d "$dir" ] || continue
    for name in $NAMES; do
      if [ -f "$dir/$name" ] && [ -x "$dir/$name" ]; then readlink -f "$dir/$name"; fi
    done
  done | sort -u
}
mapfile -t found < <(slurm_files)

if [ "${SHCSNAKE_HIDE_SLURM_INSIDE:-}" = 1 ]; then
  # inside the private namespace (see below): hide, check, run
  unset SHCSNAKE_HIDE_SLURM_INSIDE
  for file in "${found[@]}"; do
    mount --bind /dev/null "$file"
  done
  left=$(slurm_files)
  if [ -n "$left" ]; then
    echo "hide_slurm: still executable: $left" >&2
    exit 1
  fi
  exec "$@"
fi

if [ "${#found[@]}" = 0 ]; then
  echo "hide_slurm: no SLURM commands on this machine; running $1 as is"
  exec "$@"
fi
if [ "$(id -u)" != 0 ] || ! command -v unshare >/dev/null 2>&1 \
  || ! unshare --mount --propagation private mount --bind /dev/null "${found[0]}" 2>/dev/null; then
  if [ "${CI:-}" = true ]; then
    echo "hide_slurm: FAILED, cannot hide SLURM (needs root and unshare -m) and CI=true:" \
      "the suite would run with ${#found[@]} SLURM commands visible" >&2
    exit 1
  fi
  echo "hide_slurm: cannot hide SLURM (needs root and unshare -m); running $1 with" \
    "${#found[@]} SLURM commands visible" >&2
  exec "$@"
fi
echo "hide_slurm: ${#found[@]} SLURM commands hidden (/dev/null over ${found[*]})"
SHCSNAKE_HIDE_SLURM_INSIDE=1 exec unshare --mount --propagation private -- \
  bash "$(readlink -f "$0")" "$@"
