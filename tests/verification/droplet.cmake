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
# The capillary dynamics: an elliptic drop (scenes/oscillating_drop.opts, R = 0.2, sigma = 1, 10 % deformation)
# with the light outside fluid of Basilisk's src/test/oscillation.c (density ratio 1000), VOF-LES 64 x 64 (16 cells
# a diameter), 2 ranks: the period of its n = 2 mode within 3 % of Lamb's (Hydrodynamics 1932, art. 275, 2D:
# omega^2 = n (n^2 - 1) sigma / ((rho_in + rho_out) R^3), the formula of oscillation.c). Measured:
# +1.37 % (+1.13 % at 128 x 128), ~5 s. With equal densities the reference no longer holds at this La: the interface's
# viscous vorticity layer lengthens the period by ~0.85 sqrt(nu / (omega R^2)) (bench/README.md).
dcflow_test(verification_oscillating_drop_les "verification;mpi2" ${DCFLOW_PYTHON}
            ${CMAKE_CURRENT_SOURCE_DIR}/verification/check_oscillating_drop.py ${DCFLOW} "${MPIRUN_STR}"
            ${CMAKE_CURRENT_BINARY_DIR}/oscillating_drop_les -n 2 --period-tol 0.03 --
            -options_file ${OPTS}/scenes/oscillating_drop.opts -les_nx 64 -les_ny 64 -ambient_rho 0.001 -t_end 0.5
            -output_every 0.005)
# The molecular viscosity's scale: the same drop's viscous decay, nu = 1e-2 in both fluids (nu / (omega R^2) = 0.009,
# La = 4 000), VOF-LES 64 x 64, 2 ranks, to t = 1 s (8 half-swings): the amplitude's decay rate within 15 % of
# 2 n (n - 1) nu / R^2 = 4 nu / R^2 = 1.0 1/s, the 2D form of Lamb's free-drop damping (Hydrodynamics 1932, art.
# 355's dissipation method; the derivation in check_oscillating_drop.py). Measured: 0.971 (-2.9 %); at
# 128 x 128 0.914 (-8.6 %, of the order of the first correction sqrt(nu / (omega R^2)) = 9.5 %); with the cell
# viscosity doubled (les_method.cpp, mu = 2 (f mu_d + (1 - f) mu_a)) 1.779 (+77.9 %). ~8 s.
dcflow_test(verification_oscillating_drop_damping_les "verification;mpi2" ${DCFLOW_PYTHON}
            ${CMAKE_CURRENT_SOURCE_DIR}/verification/check_oscillating_drop.py ${DCFLOW} "${MPIRUN_STR}"
            ${CMAKE_CURRENT_BINARY_DIR}/oscillating_drop_damping_les -n 2 --period-tol 0.03 --rate-tol 0.15 --
            -options_file ${OPTS}/scenes/oscillating_drop.opts -les_nx 64 -les_ny 64 -ambient_rho 0.001
            -dense_nu 1e-2 -ambient_nu 1e-2 -t_end 1 -output_every 0.005)
