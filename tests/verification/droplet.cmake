# Static droplet: surface tension holds a circular drop at rest (tests/verification/check_droplet.py; the scene is
# Basilisk's src/test/spurious.c, petsc_options/scenes/static_droplet.opts, D = 0.8, sigma = 1, La = 12000). On 2
# ranks: N = 32 to t = 7.8 (10 113 steps: issue 6's drop that stays round for 10^4 steps; at least 10 000
# asserted) and N = 64 to t = 1 with the adaptive (capillary) step. Laplace jump within 1 % of
# sigma/R = 2.5; spurious Ca and its decay within measured bounds; shape error no worse than Basilisk's at the
# same resolution (tests/data/static_droplet_basilisk_spurious.csv); dt set by the capillary limit.
# ~16 s on an idle 2-core machine (9 s + 7 s), ~60 s while another job shares it.
dcflow_test(verification_static_droplet "verification;mpi2" ${DCFLOW_PYTHON}
            ${CMAKE_CURRENT_SOURCE_DIR}/verification/check_droplet.py ${DCFLOW} "${MPIRUN_STR}"
            ${CMAKE_CURRENT_BINARY_DIR}/static_droplet -n 2 --scene ${OPTS}/scenes/static_droplet.opts
            --reference ${CMAKE_CURRENT_SOURCE_DIR}/data/static_droplet_basilisk_spurious.csv
            --case 32:7.8:10000 --case 64:1)
set_tests_properties(verification_static_droplet PROPERTIES TIMEOUT 300)
