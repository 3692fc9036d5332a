# Sourced by the MPI benchmarks (after `lucent=...`): skips the run where MPI is missing,
# sets OpenMPI up for one machine (loopback, as root in a container too) and gives `mpi`,
# the mpirun command line without -np.
command -v mpirun > /dev/null || { echo "skipped: mpirun not installed (openmpi-bin)"; exit 0; }
"$lucent" --version | grep -q "MPI: yes" || { echo "skipped: lucent built without MPI (LUCENT_MPI)"; exit 0; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl_vader_single_copy_mechanism=none
export OMPI_MCA_btl=self,vader
mpi=(mpirun --oversubscribe --bind-to none)
[ "$(id -u)" -eq 0 ] && mpi+=(--allow-run-as-root)
