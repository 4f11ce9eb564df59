# A real single-node Slurm (munged, slurmctld, slurmd) running deploy/slurm/mpdqn.sbatch: needs
# root (installs slurm-wlm and munge when missing); reports SKIPPED otherwise. Label: slurm.
add_test(NAME slurm.SbatchTrainsResumesAndStopsCleanly
         COMMAND ${PROJECT_SOURCE_DIR}/tests/slurm/slurm_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(slurm.SbatchTrainsResumesAndStopsCleanly PROPERTIES
                     LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 900 RUN_SERIAL TRUE)
