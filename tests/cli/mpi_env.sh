# Sourced by the mpirun end-to-end tests after `set -euo pipefail`, with lucent, dir and
# built (ON/OFF: whether the build has MPI) set and fail() defined. Skips (exit 77) in a
# build without MPI, except under CI=true, where it fails; makes and enters the scratch
# folder; sets the environment a container needs, mpi=(mpirun ...) and on P ARGS...
if [ "$built" != ON ]; then
  [ "${CI:-}" = true ] && fail "lucent was built without MPI (scripts/install-deps.sh installs openmpi-bin libopenmpi-dev)"
  echo "skipped: lucent was built without MPI (LUCENT_MPI)"
  exit 77
fi
command -v mpirun > /dev/null || fail "mpirun is not on PATH (openmpi-bin)"
rm -rf "$dir" && mkdir -p "$dir" && cd "$dir"

# Containers: root, no CMA between processes, no network but loopback.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl_vader_single_copy_mechanism=none
export OMPI_MCA_btl=self,vader OMPI_MCA_oob_tcp_if_include=lo
mpi=(mpirun --oversubscribe)
[ "$(id -u)" -eq 0 ] && mpi+=(--allow-run-as-root)
# A rank that waits for one that is gone would hang: every run is bounded.
on() { local p=$1; shift; timeout 120 "${mpi[@]}" -np "$p" "$lucent" "$@"; }
