# Flow verification of the VOF-LES solver against analytic solutions (included by tests/CMakeLists.txt).
set(FLOW_DIR ${CMAKE_CURRENT_SOURCE_DIR}/verification)

# Taylor-Green vortex (Taylor & Green 1937; petsc_options/scenes/taylor_green.opts): N = 16, 32, 64, 128 on 2 ranks
# with one fixed dt = 5e-4 s (BDF2 time error ~4e-9, below the spatial error ~6e-5 at N = 128; see the script).
# Observed order of the L2 velocity error >= 1.8 between successive grids; kinetic-energy decay rate within 2 % of
# the exact 4 pi^2 nu on the finest grid. ~20 s on an idle 2-core machine.
dcflow_test(verification_taylor_green "verification;mpi2" ${DCFLOW_PYTHON} ${FLOW_DIR}/check_taylor_green.py
            ${DCFLOW} "${MPIRUN_STR}" ${CMAKE_CURRENT_BINARY_DIR}/taylor_green -n 2 --grids 16,32,64,128
            --dt 5e-4 --scene ${OPTS}/scenes/taylor_green.opts)

# Two-layer stratification at rest (petsc_options/scenes/stratified_rest.opts): salt water 1012 under fresh water
# 998, 80 x 40 cells, fixed dt = 0.01 s for 3000 steps (t_end 30 s). The rest state is an exact discrete
# equilibrium: max |u| <= 30 * PPE rtol * (one step's buoyancy velocity), f unchanged to 1e-9, mass to 1e-10,
# p hydrostatic (bounds and their sources in check_rest.py). ~6 s.
set(REST -options_file ${OPTS}/scenes/stratified_rest.opts -method les -les_nx 80 -les_ny 40)
dcflow_test(verification_rest_salt "verification;mpi2" ${DCFLOW_PYTHON} ${FLOW_DIR}/check_rest.py
            ${DCFLOW} "${MPIRUN_STR}" ${CMAKE_CURRENT_BINARY_DIR}/rest_salt -n 2 -- ${REST} -dt 0.01)

# The same at density ratio ~830: water 1000 kg/m^3 (nu 1e-6) under air 1.2 kg/m^3 (nu 1.5e-5, as in
# dam_break.opts). The adaptive step (the start-up gravity limit 0.5 sqrt(dx / g') = 3.9e-4 s,
# src/les/gravity.cpp) for t_end = 1 s, 2556 steps. Known defect (issue 6): this rest is not stable for long. Until
# 2026-12-13 the interface moved with u^n while BDF2 advanced the velocity, which makes an interfacial gravity wave
# grow by (omega dt)^2 / 4 per radian: from round-off to 0.24-0.27 m/s by t = 12 s at a fixed dt of 3.5-10 ms.
# With the mid-step extrapolated transport velocity (src/les/les_method.cpp) that is gone, but a growth from the
# round-off seed that e-folds in ~1.4 s remains (80 x 40, 1 rank). It does not depend on the convection scheme
# (upwind grows too) or on the time scheme (Euler too). The PPE sets only the seed: with -ppe_ksp_rtol 1e-10,
# u_max reaches 0.27 m/s by t = 32 s; at the default 1e-8, 3.7e-5 m/s at t = 20 s under hybrid SOR smoothing; under
# the Chebyshev default, 5.7e-10 at 20 s and 0.28 m/s by 56 s. Slower at 40 x 20 (1.1e-9 at 24 s) and at lower
# density ratios (1000/12, 1000/120: ~1e-11 at 20-24 s, still rising). So the fixed step of the salt case is not
# used. ~6 s.
dcflow_test(verification_rest_air "verification;mpi2" ${DCFLOW_PYTHON} ${FLOW_DIR}/check_rest.py
            ${DCFLOW} "${MPIRUN_STR}" ${CMAKE_CURRENT_BINARY_DIR}/rest_air -n 2 -- ${REST}
            -dense_rho 1000 -dense_nu 1e-6 -ambient_rho 1.2 -ambient_nu 1.5e-5 -t_end 1)
# The interface's transport velocity under BDF2: the water/air rest at a fixed dt = 5 ms for 8 s stays below
# 1e-5 m/s (measured 4.5e-8 on 2 ranks). With the interface moved by u^n instead of the mid-step extrapolation
# (before 2380405) the interfacial gravity waves grow to 6.1e-4 m/s by then. ~7 s.
dcflow_test(stability_rest_air_fixed_dt "stability;mpi2" ${DCTEST} run --dcflow ${DCFLOW} --mpiexec "${MPIRUN_STR}"
            -n 2 --out ${CMAKE_CURRENT_BINARY_DIR}/rest_air_dt --expect diag.u_max.max=0,1e-5 -- ${REST}
            -dense_rho 1000 -dense_nu 1e-6 -ambient_rho 1.2 -ambient_nu 1.5e-5 -t_end 8 -dt 0.005)

# Internal seiche (petsc_options/scenes/internal_seiche.opts): two 0.1 m layers, 1012 under 998, released from a
# 5 mm step in the interface; the period of the dense fluid's centre-of-mass swing against the linear theory of
# two layers under a rigid lid (Lamb 1932, art. 231: T = 10.59 s), within 5 %. 80 x 40 cells, 2 ranks, 27 s
# (two and a half periods): measured +1.5 % (+1.9 % before the interface moved with the mid-step velocity), the
# swing undamped. With the buoyancy halved in src/les/gravity.cpp it
# fails at +43.9 % (T ~ 1 / sqrt(g')): the flat rest above cannot see a wrong buoyancy, this does. ~3 s.
dcflow_test(verification_seiche_les "verification;mpi2" ${DCFLOW_PYTHON} ${FLOW_DIR}/check_seiche.py ${DCFLOW}
            "${MPIRUN_STR}" ${CMAKE_CURRENT_BINARY_DIR}/seiche_les -n 2 --tol 0.05 --
            -options_file ${OPTS}/scenes/internal_seiche.opts -method les -les_nx 80 -les_ny 40 -output_every 0.25)
