# ISPH (-method sph, src/sph): bad input, verification, validation, parallel and restart.
set(SPH_DAM -options_file ${OPTS}/scenes/dam_break.opts -options_file ${OPTS}/methods/sph.opts -ambient_rho 0)
set(SPH_LOCK -options_file ${OPTS}/scenes/lock_exchange.opts -options_file ${OPTS}/methods/sph.opts)

# --- cli -----------------------------------------------------------------------------------------------------
cli_error(sph_outflow 1 "option -bc_right outflow: method sph provides wall, slip and open" ${SPH_LOCK}
          -bc_right outflow)
cli_error(sph_negative_dx 1 "option -sph_dx: -1 must be > 0" ${SPH_LOCK} -sph_dx -1)
cli_error(sph_unknown_ppe 1 "Unknown option foo for -sph_ppe" ${SPH_LOCK} -sph_ppe foo)
cli_error(sph_omega 1 "option -sph_explicit_omega: 3 must be in \\(0, 2\\)" ${SPH_LOCK} -sph_explicit_omega 3)
# A step that collapses after committed steps writes their state apart (collapsed.h5) and points to the last
# checkpoint, which it keeps (the dam break with a -dt_min its Courant bound falls below at t = 0.17 s; checkpoints
# every 0.02 s). Before, the collapsed state overwrote checkpoint.h5 as "the last good state": in the dam break
# through air a particle at 2e7 m/s.
dcflow_test(cli_sph_dt_collapse cli ${DCTEST} error --code 2 --match "time step collapsed: .* the state that collapsed it \\(to look at, not to trust\\) written to [^ ]*/collapsed.h5. the last checkpoint, t = 0[.]1[0-9]* s, is [^ ]*/checkpoint.h5$"
            --out ${CMAKE_CURRENT_BINARY_DIR}/cli_sph_dt_collapse -- ${MPIRUN} -n 1 ${DCFLOW} ${SPH_DAM} -sph_dx 0.004
            -dt_min 5e-4 -checkpoint_every 0.02 -output_dir ${CMAKE_CURRENT_BINARY_DIR}/cli_sph_dt_collapse)
cli_error(sph_ksp_unused 2 "option -ppe_ksp_type was not used" ${SPH_LOCK} -sph_ppe explicit -ppe_ksp_type cg)
cli_error(sph_lapcorr_limit 1 "option -sph_laplacian_correction_limit: 2 must be in \\[0, 1\\]" ${SPH_LOCK}
          -sph_laplacian_correction_limit 2)
cli_error(sph_negative_pressure_ambient 1 "option -sph_negative_pressure clip: needs a void ambient" ${SPH_LOCK}
          -sph_negative_pressure clip)
cli_error(sph_negative_pressure_difference 1 "option -sph_negative_pressure clip: the difference gradient"
          ${SPH_DAM} -sph_pressure_gradient difference -sph_negative_pressure clip)
cli_error(sph_spacing 1 "more than 5 % apart" ${SPH_LOCK} -sph_dx 0.09)
cli_error(sph_contrast_negative 1 "option -sph_density_contrast: -1 must be > 0" ${SPH_LOCK}
          -sph_density_contrast -1)
cli_error(sph_contrast_one_fluid 1 "option -sph_density_contrast 7: needs two fluids under gravity"
          -options_file ${OPTS}/scenes/hydrostatic_tank.opts -options_file ${OPTS}/methods/sph.opts
          -sph_density_contrast 7)
cli_error(sph_contrast_dam_break 1 "K \\(rho_d - rho_a\\) / rho_a = 5826 must be <= 0.5"
          -options_file ${OPTS}/scenes/dam_break.opts -options_file ${OPTS}/methods/sph.opts
          -sph_density_contrast 7)
set(SPH_POIS -options_file ${OPTS}/scenes/poiseuille.opts -options_file ${OPTS}/methods/sph.opts -sph_dx 5e-5)
cli_error(periodic_one_side 1 "options -bc_left periodic and -bc_right wall: periodic needs both sides periodic"
          ${SPH_POIS} -bc_right wall)
cli_error(periodic_bottom_alone 1 "options -bc_bottom periodic and -bc_top wall: periodic needs both sides periodic"
          ${SPH_POIS} -bc_bottom periodic)
cli_error(periodic_bottom 1 "option -bc_bottom periodic: method sph provides periodic sides left and right only"
          ${SPH_POIS} -bc_bottom periodic -bc_top periodic)
cli_error(periodic_short 1 "option -domain_lx 0.0002: a periodic box must be longer than twice the neighbour"
          ${SPH_POIS} -domain_lx 2e-4)
cli_error(gravity_none 1 "options -gravity 0 and -gravity_x 0: effect gravity needs a body force" ${SPH_POIS}
          -gravity_x 0)
cli_error(gravity_x_unlisted 1 "belongs to effect 'gravity', which -effects does not list" ${SPH_POIS} -effects viscosity)
cli_error(sph_beta_max 1 "option -sph_wall_beta_max: 0.5 must be >= 1" ${SPH_POIS} -sph_wall_beta_max 0.5)

# --- verification: the two PPE solvers of eq. 7 agree on the same particles (a hydrostatic tank, void above) --
dcflow_test(verification_sph_ppe "verification;mpi2" ${DCFLOW_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/sph/check_ppe.py
            ${DCFLOW} "${MPIRUN_STR}" ${CMAKE_CURRENT_BINARY_DIR}/sph_ppe -n 2 --rtol 1e-6 -- -method sph
            -scene tank -domain_lx 0.1 -domain_ly 0.1 -dense_region 0,0,0.1,0.08 -ambient_rho 0 -dense_rho 1000
            -gravity 9.81 -effects gravity,interface -sph_dx 0.005 -t_end 1)
# The same on a moving lock exchange (restarted at t = 3 s from an assembled run, dx = 1 cm), where the walls' fixed
# rows enter the system: explicit sweeps to -sph_explicit_rtol 1e-6 match the assembled pressure to 2.2e-5 of
# max |p| (bar 4e-5). With the fixed rows' right-hand sides counted in ||b|| (an earlier stopping test)
# the sweeps stopped early, at 8.0e-5.
string(REPLACE ";" " " SPH_LOCK_STR "${SPH_LOCK}")
dcflow_test(verification_sph_ppe_moving "verification;mpi2" sh -c "${MPIRUN_STR} -n 2 ${DCFLOW} ${SPH_LOCK_STR} -sph_dx 0.01 -t_end 3 -output_dir sph_ppe_prep -output_overwrite > /dev/null && ${DCFLOW_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/sph/check_ppe.py ${DCFLOW} \"${MPIRUN_STR}\" ${CMAKE_CURRENT_BINARY_DIR}/sph_ppe_moving -n 2 --rtol 4e-5 --explicit-rtol 1e-6 -- ${SPH_LOCK_STR} -sph_dx 0.01 -t_end 10 -restart sph_ppe_prep/checkpoint.h5")
# A checkpoint restarts only under the contrast it ran (the prep run to t = 0.1 s writes one).
dcflow_test(cli_sph_contrast_restart cli ${DCTEST} error --match "-sph_density_contrast is 7 there, 1 in this run" --out ${CMAKE_CURRENT_BINARY_DIR}/cli_sph_contrast_restart -- sh -c "${MPIRUN_STR} -n 1 ${DCFLOW} ${SPH_LOCK_STR} -sph_dx 0.02 -sph_density_contrast 7 -t_end 0.1 -output_dir cli_contrast_prep -output_overwrite > /dev/null && ${MPIRUN_STR} -n 1 ${DCFLOW} ${SPH_LOCK_STR} -sph_dx 0.02 -max_steps 2 -restart cli_contrast_prep/checkpoint.h5 -output_dir ${CMAKE_CURRENT_BINARY_DIR}/cli_sph_contrast_restart")
# The PPE source's scale (eq. 6): the first-step pressure of the Taylor-Green vortex (scenes/taylor_green.opts, dx =
# 2 cm, 2 ranks) fitted to c + A (cos 2 pi x + cos 2 pi y) over the fluid 0.2 m or more from the walls, against
# Taylor & Green's (1937) A = rho U0^2 / 4 = 250 Pa, within 3 %. From a solenoidal start the interior pressure comes
# from the source, linearly (a source x 0.9 scaled A by 0.904; the rest is the walls' Neumann condition). A
# hydrostatic tank's does not: the dummy walls' outer layers or the Neumann walls carry it, and its first-step bed
# pressure moved by 0.33 % (dummy walls) and 6e-6 relative (Neumann walls) under a source x 0.9. Measured
# with Neumann walls, the corrected gradient and Laplacian (methods/sph_free_surface.opts), Wendland
# kernel, h = 1.6 dx: 0.9950 (0.9953 at dx = 1 cm; cubic, h = 1.3 dx: 1.030); with the source x 0.9 in
# sph_method.cpp: 0.8995. ~2 s.
dcflow_test(verification_sph_tg_pressure "verification;mpi2" ${DCFLOW_PYTHON}
            ${CMAKE_CURRENT_SOURCE_DIR}/sph/check_tg_pressure.py ${DCFLOW} "${MPIRUN_STR}"
            ${CMAKE_CURRENT_BINARY_DIR}/sph_tg_pressure -n 2 --band 0.97,1.03 --margin 0.2 -- -options_file
            ${OPTS}/scenes/taylor_green.opts -options_file ${OPTS}/methods/sph.opts -options_file
            ${OPTS}/methods/sph_free_surface.opts -sph_kernel wendland -sph_h_factor 1.6 -sph_dx 0.02)
# The pressure level of a hydrostatic tank (scenes/hydrostatic_tank.opts, dx = 5 mm): the time-mean bed pressure
# over t in [0.2, 1] s against rho g (H - dx/2), in [0.95, 1.30]. Measured here 1.17 (the tank is not at rest
# yet: issue 4); with the Colagrossi gradient halved 1.94, which no front-based test notices.
dcflow_test(verification_sph_tank_pressure "verification;mpi2" ${DCFLOW_PYTHON}
            ${CMAKE_CURRENT_SOURCE_DIR}/sph/check_tank.py ${DCFLOW} "${MPIRUN_STR}" ${CMAKE_CURRENT_BINARY_DIR}/sph_tank
            -n 2 --depth 0.2 --dx 0.005 --band 0.95,1.30 -- -options_file ${OPTS}/scenes/hydrostatic_tank.opts
            -options_file ${OPTS}/methods/sph.opts -sph_dx 0.005 -output_every 0.05)
# The hydrostatic tank at rest (issue 4), with the walls, gradient and Laplacian that make it a discrete rest
# state (methods/sph_free_surface.opts: -sph_wall_pressure neumann, -sph_pressure_gradient difference,
# -sph_laplacian_correction). Over 2 s
# (2 155 steps, 2 ranks): the time-mean bed pressure within 1 % of rho g (H - dx/2) (measured 1.0000) and no
# particle faster than 2 mm/s (measured 0.6 mm/s; the default ISPH reaches 1.2 m/s within 0.3 s). Without the
# Laplacian correction the surface rows lift off and the tank blows up after ~1.2 s; with the dummy walls u_max
# passes 0.05 m/s within 0.02 s.
dcflow_test(verification_sph_tank_rest "verification;mpi2" ${DCFLOW_PYTHON}
            ${CMAKE_CURRENT_SOURCE_DIR}/sph/check_tank.py ${DCFLOW} "${MPIRUN_STR}" ${CMAKE_CURRENT_BINARY_DIR}/sph_rest
            -n 2 --depth 0.2 --dx 0.005 --band 0.99,1.01 --umax 2e-3 -- -options_file
            ${OPTS}/scenes/hydrostatic_tank.opts -options_file ${OPTS}/methods/sph.opts -options_file
            ${OPTS}/methods/sph_free_surface.opts -t_end 2 -output_every 0.1)
# Plane Poiseuille start-up flow (scenes/poiseuille.opts: Morris, Fox & Zhu 1997, section 5.1: plates L = 1 mm
# apart, nu = 1e-6, F = 1e-4 m/s^2, Re = 0.0125, periodic in x) against the series solution, L / dx = 20, 2 ranks,
# the viscous step limit (1 894 steps to t = 1 s). Largest error over the particles relative to F L^2 / (8 nu):
# at steady state <= 2 % (the issue's bar; measured 0.06 %), at every snapshot of the start-up from t = 0.02 s
# (Morris et al.'s Fig. 3 times among them) <= 1 % (measured 0.10 %). With Morris et al.'s wall factor cap 1.5
# (-sph_wall_beta_max 1.5) it fails at 3.96 %; without the closed box's pressure level (-sph_pressure_level 0) at
# 9.0 % (the level drifts and the Colagrossi gradient, p_a + p_b, turns it into a drag).
dcflow_test(verification_sph_poiseuille "verification;mpi2" ${DCFLOW_PYTHON}
            ${CMAKE_CURRENT_SOURCE_DIR}/sph/check_poiseuille.py ${DCFLOW} "${MPIRUN_STR}"
            ${CMAKE_CURRENT_BINARY_DIR}/sph_pois -n 2 --steady-tol 0.02 --transient-tol 0.01 -- ${SPH_POIS}
            -output_every 0.0225)
# The same at Re = 1 (F = 8e-3 m/s^2, u_max 1 mm/s) to t = 2 s: the particles cross the periodic ends 2.5 times on
# average, through the halo's shifted ghosts and the wrap at each migration, and the profile stays within 2 %
# (measured 0.70 % steady, 1.05 % worst during the start-up).
dcflow_test(verification_sph_poiseuille_re1 "verification;mpi2" ${DCFLOW_PYTHON}
            ${CMAKE_CURRENT_SOURCE_DIR}/sph/check_poiseuille.py ${DCFLOW} "${MPIRUN_STR}"
            ${CMAKE_CURRENT_BINARY_DIR}/sph_pois_re1 -n 2 --steady-tol 0.02 --transient-tol 0.02 --wrap 2 --
            ${SPH_POIS} -gravity_x 8e-3 -t_end 2 -output_every 0.05)
# Neighbour lists rebuilt every 20 steps with a skin never miss a pair inside the support (brute force each step).
dcflow_test(verification_sph_neighbours "verification;mpi2" ${DCTEST} run --dcflow ${DCFLOW}
            --mpiexec "${MPIRUN_STR}" -n 2 --out ${CMAKE_CURRENT_BINARY_DIR}/sph_nbr
            --expect diag.nbr_missed.max=0,0 --expect diag.nbr_rebuilds.last=2,1000 -- ${SPH_DAM} -sph_dx 0.004
            -t_end 0.1 -sph_check_neighbours)
# At Courant 0.4 a step would carry the fastest particle 0.52 spacings, past half the skin of one spacing, which
# a list built at the step's start cannot cover: the adaptive step is held to the skin instead (dt "(skin)"), so
# no step outruns its lists (sph_skin_exceeded 0; measured 0 in 90 steps, every one held by the skin). Without
# that bound: 22 of 70 steps exceeded it, and the test failed.
dcflow_test(verification_sph_neighbours_skin "verification;mpi2" ${DCTEST} run --dcflow ${DCFLOW}
            --mpiexec "${MPIRUN_STR}" -n 2 --out ${CMAKE_CURRENT_BINARY_DIR}/sph_nbr_skin
            --expect diag.nbr_missed.max=0,0 --expect sph_skin_exceeded=0,0 -- ${SPH_DAM} -sph_dx 0.004
            -t_end 0.1 -sph_check_neighbours -sph_cfl 0.4 -sph_cfl_max 0.6)
# A fixed -dt the skin cannot cover (1.5e-3 s at dx 4 mm: the surge moves 0.5 spacings a step from t = 0.07 s) is
# counted and warned about once, not hidden (measured 55 of 100 steps to t = 0.15 s).
dcflow_test(cli_sph_skin_exceeded cli ${DCTEST} run --dcflow ${DCFLOW} --mpiexec "${MPIRUN_STR}" -n 1
            --out ${CMAKE_CURRENT_BINARY_DIR}/sph_skin_fixed --expect sph_skin_exceeded=1,100 -- ${SPH_DAM}
            -sph_dx 0.004 -t_end 0.15 -dt 1.5e-3 -sph_cfl_max 5)

# A fixed step far below the stable one keeps the flow (-sph_residual_time auto): the lock exchange at dx 2 cm,
# dt = 2e-4 s (6 000 steps, ~25 s on 2 ranks), kinetic energy at t = 1.2 s from 80 % to 110 % of dcflow's VOF-LES
# (methods/les.opts, 400 x 40, 1 rank: 0.06372 J/m). Measured 0.05358 (-15.9 %, with the
# top corners' wall blocks); the adaptive step gives 0.06714 (+5.4 %; at Courant 0.1 / 0.05: 0.06297 / 0.06232).
# With the projection's residual removed whole every step (-sph_residual_time 0, eq. 6 as written) the pressure
# grows as 1/dt and the current stalls: 0.00583 (-91 %), and the test fails. Without the corner blocks
# the band was 10 % (measured -3.7 %, eq. 6 as written -27 %): their absence let a particle in each top corner be pushed
# into the corner and put back by the wall guard every step (6 540 times in the 6 000 steps), a pump that drove
# the flow harder the more steps it took. A longer residual time closes the gap (-sph_residual_time 0.1 / 0.3:
# 0.06101 / 0.06617); the auto rule (the stable step's limit, 0.03 s here) is not changed (bench/README).
dcflow_test(verification_sph_fixed_dt "verification;mpi2" ${DCTEST} run --dcflow ${DCFLOW} --mpiexec "${MPIRUN_STR}"
            -n 2 --out ${CMAKE_CURRENT_BINARY_DIR}/sph_fixed_dt --expect kinetic_energy=0.05098,0.07009 --
            ${SPH_LOCK} -sph_dx 0.02 -t_end 1.2 -dt 2e-4)
# Its restart is exact: the relaxation's time (the stable step's limit) comes from the checkpointed state, so 50 +
# 50 steps give the unbroken 100 steps' particles to the bit (measured: every field 0 apart).
dcflow_test(restart_sph_fixed_dt "mpi2;stability" ${DCTEST} restart --dcflow ${DCFLOW} --mpiexec "${MPIRUN_STR}" -n 2
            --steps 50 --rtol 0 --out ${CMAKE_CURRENT_BINARY_DIR}/restart_sph_fixed_dt -- ${SPH_LOCK} -sph_dx 0.02
            -dt 2e-4 -t_end 1)
cli_error(sph_residual_time_negative 1 "option -sph_residual_time: -2 must be >= 0" ${SPH_LOCK} -sph_residual_time -2)

# --- validation ------------------------------------------------------------------------------------------------
# Lock exchange at the real saltwater ratio 1012/998, g = 9.81 (the paper had to enlarge the difference):
# Fr = U / sqrt(g'H) in [0.40, 0.50] as for the LES (Benjamin 1968: 0.5 without losses). dx = 0.01 m, 2 ranks.
# No clumping nor gaps in the interior over the ~760 steps (issue 6): the 1st percentile of the nearest-neighbour
# distance of the interior particles (two spacings from the walls) >= 0.4 dx (measured 0.49), its 99th percentile
# and maximum <= 1.3 and 1.5 dx (1.03, 1.18). Without the shifting's anti-clumping term (0.2 (W / W(dx))^4) the
# 1st percentile falls to 0.18 and the minimum to 0.004 dx, while Fr stays in band. The minimum's bound, 0.02 dx,
# is for that failure only: one light and one dense particle at the interface can pass within 0.07 dx of each
# other for ~3 rows and part again (the cubic spline's pull-free core). Measured over 11 runs at Courant
# numbers 0.19-0.21: minimum 0.067-0.44, three runs below 0.3 (this one 0.067 at t = 3.74 s; the 1st percentile
# 0.49-0.50 in all); Fr 0.453-0.477. Since the top corners' wall blocks: Fr 0.4579, minimum 0.416. Under -sph_kernel wendland none (6 runs: minimum >= 0.69, 1st percentile
# >= 0.81), but its Poiseuille flow is 2.9 % fast at h = 1.3 dx, so the cubic spline stays the default.
dcflow_test(validation_lock_exchange_sph "validation;mpi2;stability" ${DCTEST} run --dcflow ${DCFLOW}
            --mpiexec "${MPIRUN_STR}" -n 2 --out ${CMAKE_CURRENT_BINARY_DIR}/lock_sph
            --expect front_fr=0.40,0.50 --expect diag.mass_dense.relchange=0,1e-12 --expect diag.nn_min.min=0.02,1
            --expect diag.nn_p01.min=0.4,1 --expect diag.nn_p99.max=1,1.3 --expect diag.nn_max.max=1,1.5 --
            ${SPH_LOCK} -sph_dx 0.01)
# The paper's device for its small density difference (methods/sph_paper_variant.opts, -sph_density_contrast 7:
# 7 times the difference under g / 7; Ghasemi et al. 2010 section 5-1) on the default ISPH: g' and the band are
# unchanged, Fr measured 0.4627 in 732 steps (0.4579 without it); the dense mass is the enlarged density's,
# 0.3 x 0.2 m^2 x (998 + 7 x 14) kg/m^3 = 65.76 kg/m (60.72 at the scene's 1012). With g kept instead of g / 7
# the front ran sqrt(7) times as fast: Fr 1.217, and the test failed.
dcflow_test(validation_lock_exchange_sph_contrast "validation;mpi2" ${DCTEST} run --dcflow ${DCFLOW}
            --mpiexec "${MPIRUN_STR}" -n 2 --out ${CMAKE_CURRENT_BINARY_DIR}/lock_sph_contrast
            --expect front_fr=0.40,0.50 --expect mass_dense=65.75,65.77 --
            ${SPH_LOCK} -sph_dx 0.01 -options_file ${OPTS}/methods/sph_paper_variant.opts)
# The paper's ISPH at the real ratio (methods/sph_paper.opts: the explicit Farahani PPE, eq. 7 / 8's pair
# coupling, a search every 50 steps; the stratification's hydrostatic pressure out of the PPE and shifting) at dx
# 1 cm and dt 5e-4 s (25 times the paper's; 12 200 steps to t/t0 = 5, ~75 s on 2 ranks): Fr over t/t0 in [2, 5]
# in the band. Measured 0.4798 on 1 and 2 ranks; 0.4691 on 2 with the heavy fluid's wave bound
# (under a fixed -dt the residual time is the stable step's); 0.4658 with the top corners' wall
# blocks. The paper's scheme as written (+
# sph_paper_literal.opts: g on every particle, no shifting) gives 0.2701, g on every particle with the shifting
# kept 0.2297: the test fails. Without the shifting alone it stays in band here (0.4322; at dx 7.5 mm and dt 2e-4
# Fr 0.39).
dcflow_test(validation_lock_exchange_sph_paper "validation;mpi2" ${DCTEST} run --dcflow ${DCFLOW}
            --mpiexec "${MPIRUN_STR}" -n 2 --out ${CMAKE_CURRENT_BINARY_DIR}/lock_sph_paper --expect front_fr=0.40,0.50
            -- -options_file ${OPTS}/scenes/lock_exchange.opts -options_file ${OPTS}/methods/sph_paper.opts
            -sph_dx 0.01 -dt 5e-4 -t_end 6.1)
# Dam break, void above, 5 000 particles (dx = 2 mm, as the paper's Fig. 2): surge front against Martin & Moyce
# (1952). Measured here: 7.8 % mean relative error in Z on 2 ranks (the issue's target is 5 %: not met);
# 8.47 % with the pull clipped (-sph_negative_pressure clip, the default with a void ambient).
# The converged gateless solution is itself 7.6 % from the experiment (the VOF-LES at 640 x 240; next test).
dcflow_test(validation_dam_break_sph "validation;mpi2" ${DCFLOW_PYTHON}
            ${CMAKE_CURRENT_SOURCE_DIR}/validation/check_dam_break.py ${DCFLOW} "${MPIRUN_STR}"
            ${CMAKE_CURRENT_BINARY_DIR}/dam_sph -n 2 --max-error 0.10 -- ${SPH_DAM} -sph_dx 0.002)
# The same run against the VOF-LES on 160 x 60 (air above) instead of the experiment: the two methods' fronts at
# Martin & Moyce's T (bench/dam_convergence.py: the LES converges to 0.57 % between 320 x 120 and
# 640 x 240, itself 7.6 % from the experiment, +11 % over the release; the ISPH approaches it, 6.6 / 4.9 / 3.5 /
# 2.8 / 3.0 % at dx 4 / 3 / 2 / 1.5 / 1 mm). Measured 3.69 % against 160 x 60 (2 ranks); the 3 mm run's 5.0 % and
# the 4 mm run's 5.9 % fail it. Not caught: a pressure correction scaled by 0.9 (2.93 %; the next step's density
# source makes up for it), and g (the comparison is Froude-scaled).
dcflow_test(verification_dam_break_sph_les "verification;mpi2" ${DCFLOW_PYTHON}
            ${CMAKE_CURRENT_SOURCE_DIR}/validation/check_dam_break.py ${DCFLOW} "${MPIRUN_STR}"
            ${CMAKE_CURRENT_BINARY_DIR}/dam_sph_les -n 2 --max-error 0.045 --reference-opts
            "-options_file ${OPTS}/scenes/dam_break.opts -options_file ${OPTS}/methods/les.opts -les_nx 160 -les_ny 60"
            -- ${SPH_DAM} -sph_dx 0.002)
# The same with the Smagorinsky sub-particle-scale model (-sph_sgs smagorinsky, Cs 0.12): 5.41 / 5.31 / 5.25 / 5.41 %
# at dx 5 / 4 / 3 / 2 mm against laminar 4.32 / 5.27 / 6.02 / 8.02 %: the error no longer grows with
# resolution; what is left is the gateless release (+14 % at T = 1.19). dx 3 mm here, ~15 s. With the pull
# clipped (-sph_negative_pressure clip, the default since): 4.72 % at 3 mm, 5.03 % at 2 mm (laminar 8.47 %).
dcflow_test(validation_dam_break_sph_sgs "validation;mpi2" ${DCFLOW_PYTHON}
            ${CMAKE_CURRENT_SOURCE_DIR}/validation/check_dam_break.py ${DCFLOW} "${MPIRUN_STR}"
            ${CMAKE_CURRENT_BINARY_DIR}/dam_sph_sgs -n 2 --max-error 0.06 -- ${SPH_DAM} -sph_dx 0.003 -sph_sgs smagorinsky)
# The same laminar run with the log-law wall function (-sph_wall_function loglaw): the bed's shear at y+ ~ 100,
# which the resolved no-slip puts 6 times too low, slows the surge: 6.02 % on 2 ranks (1 rank 6.15 %; to t = 0.37 s
# 5.98 % over 17 points) against 8.47 % without it, which fails the bound.
dcflow_test(validation_dam_break_sph_wall_function "validation;mpi2" ${DCFLOW_PYTHON}
            ${CMAKE_CURRENT_SOURCE_DIR}/validation/check_dam_break.py ${DCFLOW} "${MPIRUN_STR}"
            ${CMAKE_CURRENT_BINARY_DIR}/dam_sph_wall_function -n 2 --max-error 0.07 -- ${SPH_DAM} -sph_dx 0.002
            -sph_wall_function loglaw)
# The cheapest ISPH of the DFSPH comparison (bench/README.md: the dam break at 20 000 particles 1.45-1.86x DFSPH's
# CPU time on one core): Courant 0.4 with the least skin it needs (1.3), the SGS model, CG + ICC stopped at 1e-4
# (solvers/ppe_icc_rtol4.opts), at the paper's ~5 000 particles (dx 2 mm), t = 0.25 s: 5.57 % (skin 1.5: 5.55 %,
# and 5.58 % at rtol 1e-8), ~7 s, no step past half the skin. Fails without the SGS model (7.68 %).
dcflow_test(validation_dam_break_sph_fast "validation;mpi2" ${DCFLOW_PYTHON}
            ${CMAKE_CURRENT_SOURCE_DIR}/validation/check_dam_break.py ${DCFLOW} "${MPIRUN_STR}"
            ${CMAKE_CURRENT_BINARY_DIR}/dam_sph_fast -n 2 --max-error 0.06 -- ${SPH_DAM} -sph_dx 0.002 -sph_sgs smagorinsky
            -sph_cfl 0.4 -sph_cfl_max 0.6 -sph_skin 1.3 -options_file ${OPTS}/solvers/ppe_icc_rtol4.opts)
# The model's term against the steady plane Poiseuille flow of the mixing-length viscosity nu + (Cs dx)^2 |u'| it
# gives a simple shear (Cs = 2, F = 0.4 m/s^2: nu_t up to 0.96 nu; the laminar profile is 71 % faster): measured
# 0.56 % (bound 2 %); with |S| = sqrt(S:S) instead of sqrt(2 S:S) it fails at 9.3 %.
dcflow_test(verification_sph_sgs_poiseuille "verification;mpi2" ${DCFLOW_PYTHON}
            ${CMAKE_CURRENT_SOURCE_DIR}/sph/check_poiseuille.py ${DCFLOW} "${MPIRUN_STR}"
            ${CMAKE_CURRENT_BINARY_DIR}/sph_pois_sgs -n 2 --steady-tol 0.02 --sgs -- ${SPH_POIS} -sph_sgs smagorinsky
            -sph_sgs_cs 2 -gravity_x 0.4 -t_end 1 -output_every 0.5)
cli_error(sph_sgs_cs_without_model 1 "option -sph_sgs_cs was not used" ${SPH_LOCK} -sph_sgs_cs 0.1)
cli_error(sph_sgs_unknown 1 "Unknown option dynamic for -sph_sgs" ${SPH_LOCK} -sph_sgs dynamic)
cli_error(sph_wall_function_unknown 1 "Unknown option spalding for -sph_wall_function" ${SPH_LOCK}
          -sph_wall_function spalding)
cli_error(sph_wall_function_inviscid 1 "option -sph_wall_function loglaw: needs effect viscosity in -effects"
          -options_file ${CMAKE_CURRENT_BINARY_DIR}/inviscid.opts -options_file ${OPTS}/methods/sph.opts
          -sph_wall_function loglaw)
# An option of an effect the scene does not list is refused by name (the effect is never constructed).
cli_error(sph_option_of_absent_effect 1 "option -sph_buoyancy full: needs effect gravity in -effects"
          -options_file ${OPTS}/scenes/taylor_green.opts -options_file ${OPTS}/methods/sph.opts -sph_buoyancy full)
cli_error(sph_wall_function_no_wall 1 "option -sph_wall_function loglaw: the scene has no no-slip wall"
          -options_file ${OPTS}/scenes/taylor_green.opts -options_file ${OPTS}/methods/sph.opts
          -sph_wall_function loglaw)
cli_error(sph_surface_tension_void 1 "option -effects surface_tension: method sph takes the capillary force"
          ${SPH_DAM} -effects gravity,viscosity,interface,surface_tension -surface_tension_sigma 0.07)

# --- surface tension: the CSF of multi-phase SPH (src/sph/surface_tension.cpp) ------------------------------------
# Basilisk's static drop (scenes/static_droplet.opts: D = 0.8, sigma = 1, La = 12 000, equal densities) under
# -method sph at dx = D / 32 (1 600 particles, 2 ranks, the capillary step: 1 712 steps to t = 1), against
# Young-Laplace over the snapshots t in [0.1, 0.9]: the pressure jump within 2 % of sigma / R, the curvature
# within 3 % of 1 / R (R the drop's area-equivalent radius), the drop round to within 1 spacing, and the spurious
# currents below Ca = u_max mu / sigma = 2.5e-3. Measured on 1 rank: jump -1.2 to +0.9 % a snapshot,
# curvature +0.8 to +1.5 %, roundness 0.17-0.45 dx, Ca 1.1e-3; with the raw colour and curvature (no
# smoothing) Ca 5.5e-3; with the force's sign reversed the drop tears apart.
dcflow_test(verification_sph_static_droplet "verification;mpi2" ${DCFLOW_PYTHON}
            ${CMAKE_CURRENT_SOURCE_DIR}/sph/check_sph_droplet.py ${DCFLOW} "${MPIRUN_STR}"
            ${CMAKE_CURRENT_BINARY_DIR}/sph_droplet -n 2 --sigma 1 --mu 0.0081649658 --dx 0.025 --from 0.1
            --jump-tol 0.02 --kappa-tol 0.03 --round-max 1.0 --ca-max 2.5e-3 --
            -options_file ${OPTS}/scenes/static_droplet.opts -options_file ${OPTS}/methods/sph.opts -sph_dx 0.025
            -output_every 0.1)

# --- effect diffusion: miscible fluids, the particles' dense fraction c (src/sph/diffusion.cpp) -----------------
# Two half-spaces at rest without gravity, dense for x < 0.1 m, in a closed 0.2 x 0.04 m box (8 rows of particles
# at dx 5 mm, every one within the support of a side wall), kappa 1e-4 m^2/s, to t = 2 s (38 steps at the
# diffusion limit 0.125 h^2 / kappa): c against the exact erfc((x - 0.1) / (2 sqrt(kappa t))) / 2 of two
# half-spaces (Crank 1975, The Mathematics of Diffusion, eq. 2.14; the end walls 3.5 diffusion lengths away
# change it by < 3e-7). Measured: the largest difference 0.0012 (bound 0.004), the best-fitting kappa
# 0.991 kappa, the dense volume sum c unchanged to 2.2e-16, the largest step weight 0.535 (c bounded below 1).
# With the coefficient 2 kappa doubled: 0.083; halved: 0.086; x 1.1: 0.0105; without the walls' images (the first
# rows beside a wall then diffuse along it at half the rate): 0.0130, best-fitting kappa 0.928. ~2 s.
set(SPH_DIFF1D -options_file ${OPTS}/methods/sph.opts -scene diffusion_1d -domain_lx 0.2 -domain_ly 0.04
    -bc_left wall -bc_right wall -bc_bottom wall -bc_top wall -effects diffusion -dense_rho 1012 -ambient_rho 998
    -diffusion_kappa 1e-4 -dense_region 0,0,0.1,0.04 -sph_dx 0.005 -t_end 2 -output_every 0.5)
dcflow_test(verification_sph_diffusion_erfc "verification;mpi2" ${DCFLOW_PYTHON}
            ${CMAKE_CURRENT_SOURCE_DIR}/sph/check_diffusion.py ${DCFLOW} "${MPIRUN_STR}"
            ${CMAKE_CURRENT_BINARY_DIR}/sph_diffusion_erfc -n 2 --step-x 0.1 --profile-tol 0.004 --mass-tol 1e-13
            -- ${SPH_DIFF1D})
# The dense mass of a moving, mixing current: the miscible lock exchange at kappa 1e-4 m^2/s (diffusion lengths of
# several spacings), dx 1 cm, 2 ranks, to t = 3 s (191 steps, 78 migrations): sum c over the snapshots unchanged
# to 1e-13 relative and c in [0, 1]. Measured: 0 (to the last bit of the sum); with the pair's
# coefficient taken as (1 + rho0_b / rho0_a) kappa, the form on the mass fraction, which is not antisymmetric in
# the volume fraction: 5.2e-4. ~8 s.
dcflow_test(verification_sph_diffusion_mass "verification;mpi2" ${DCFLOW_PYTHON}
            ${CMAKE_CURRENT_SOURCE_DIR}/sph/check_diffusion.py ${DCFLOW} "${MPIRUN_STR}"
            ${CMAKE_CURRENT_BINARY_DIR}/sph_diffusion_mass -n 2 --mass-tol 1e-13 -- -options_file
            ${OPTS}/scenes/lock_exchange_miscible.opts -options_file ${OPTS}/methods/sph.opts -sph_dx 0.01
            -diffusion_kappa 1e-4 -t_end 3 -output_every 0.5)
# The miscible lock exchange as the scene gives it (kappa 1.5e-9 m^2/s) under methods/sph.opts at dx 1 cm against
# the VOF-LES's miscible front on 200 x 20 cells (methods/les_coarse.opts), 2 ranks, to t = 8 s (t/t0 6.6): the
# front's Froude number (fitted from t/t0 = 2) and its positions at the paper's t/t0 = 3.7 and 6.6 (Ghasemi et al.
# 2010, Fig. 6) within 5 %. Measured: Fr 0.4625 against 0.4608 (+0.37 %), the front +2.58 % and +1.08
# %; to t = 12 s Fr 0.4542 against 0.4573 (-0.67 %; on 1 rank 0.4649, +1.7 %: the immiscible lock exchange's
# Fr, too, parts by 1.4 % between 1 and 2 ranks over those 12 s, its fronts the same to 0.01 % up to t/t0 = 5 and
# to 0.5 % at 6.6, round-off amplified by the current). At dx 2 cm the ISPH's Fr is 11 % low and the test fails. The
# diffusion length over the run, sqrt(kappa t) ~ 0.1 mm, is 1 % of a spacing: what mixes here is the LES's
# scalar transport, and this checks the mixture's density, buoyancy and phase (front) end to end, not kappa.
# ~45 s (the ISPH's 510 steps ~35 s).
dcflow_test(verification_lock_exchange_miscible_sph_les "verification;mpi2" ${DCFLOW_PYTHON}
            ${CMAKE_CURRENT_SOURCE_DIR}/validation/check_front.py ${DCFLOW} "${MPIRUN_STR}"
            ${CMAKE_CURRENT_BINARY_DIR}/miscible_sph_les -n 2 --at 3.7,6.6 --tol 0.05 --reference-opts
            "-options_file ${OPTS}/scenes/lock_exchange_miscible.opts -options_file ${OPTS}/methods/les_coarse.opts -t_end 8"
            -- -options_file ${OPTS}/scenes/lock_exchange_miscible.opts -options_file ${OPTS}/methods/sph.opts
            -sph_dx 0.01 -t_end 8)
# The dense fraction migrates with its particles and reaches the ghosts: 1 and 2 ranks agree (measured:
# front and dense mass identical, the kinetic energy 2.2e-9 apart over 127 steps), a restart on 2 ranks repeats
# the unbroken run to the bit (c in the checkpoint; restarted at step 30 of 60, between two list builds; the run's
# largest diffusion weight, summary.json, the whole run's) and from 2 ranks to 1 to solver tolerance (c 3.2e-10
# apart). kappa 1e-4 m^2/s, so that c changes.
set(SPH_MISCIBLE -options_file ${OPTS}/scenes/lock_exchange_miscible.opts -options_file ${OPTS}/methods/sph.opts
    -diffusion_kappa 1e-4)
dcflow_test(mpi2_sph_miscible_ranks mpi2 ${DCTEST} ranks --dcflow ${DCFLOW} --mpiexec "${MPIRUN_STR}" --rtol 1e-6
            --out ${CMAKE_CURRENT_BINARY_DIR}/sph_miscible_ranks -- ${SPH_MISCIBLE} -sph_dx 0.01 -t_end 2)
dcflow_test(restart_sph_miscible_n2 "mpi2;stability" ${DCTEST} restart --dcflow ${DCFLOW} --mpiexec "${MPIRUN_STR}"
            -n 2 --steps 30 --rtol 0 --same sph_diffusion_weight_max --same-range 1e-3,1
            --out ${CMAKE_CURRENT_BINARY_DIR}/restart_sph_miscible -- ${SPH_MISCIBLE} -sph_dx 0.02)
dcflow_test(restart_sph_miscible_2to1 "mpi2;stability" ${DCTEST} restart --dcflow ${DCFLOW} --mpiexec
            "${MPIRUN_STR}" -n 2 --n2 1 --steps 30 --rtol 1e-6 --out ${CMAKE_CURRENT_BINARY_DIR}/restart_sph_miscible21
            -- ${SPH_MISCIBLE} -sph_dx 0.02)
cli_error(sph_diffusion_void 1 "option -sph_ambient void: effect diffusion mixes the dense fluid with the ambient"
          ${SPH_MISCIBLE} -sph_dx 0.02 -sph_ambient void)
cli_error(sph_diffusion_no_ambient 1 "option -ambient_rho 0: effect diffusion mixes the dense fluid" ${SPH_MISCIBLE}
          -sph_dx 0.02 -ambient_rho 0)

# --- parallel and restart --------------------------------------------------------------------------------------
dcflow_test(mpi2_sph_ranks mpi2 ${DCTEST} ranks --dcflow ${DCFLOW} --mpiexec "${MPIRUN_STR}" --rtol 1e-6
            --out ${CMAKE_CURRENT_BINARY_DIR}/sph_ranks -- ${SPH_DAM} -sph_dx 0.004 -t_end 0.04)
# The Smagorinsky sub-particle-scale model on 1 and 2 ranks (its eddy viscosity is a second neighbour sum, taken
# over the ghost halo): the same front and kinetic-energy history to solver tolerance (measured: the
# front identical, the kinetic energy 2.1e-10 apart).
dcflow_test(mpi2_sph_sgs_ranks mpi2 ${DCTEST} ranks --dcflow ${DCFLOW} --mpiexec "${MPIRUN_STR}" --rtol 1e-6
            --out ${CMAKE_CURRENT_BINARY_DIR}/sph_sgs_ranks -- ${SPH_DAM} -sph_dx 0.004 -t_end 0.04
            -sph_sgs smagorinsky)
# The surface tension on 1 and 2 ranks (three neighbour sums, each over the ghost halo): the static drop's
# kinetic-energy history to solver tolerance.
dcflow_test(mpi2_sph_surface_tension_ranks mpi2 ${DCTEST} ranks --dcflow ${DCFLOW} --mpiexec "${MPIRUN_STR}"
            --rtol 1e-6 --out ${CMAKE_CURRENT_BINARY_DIR}/sph_st_ranks -- -options_file
            ${OPTS}/scenes/static_droplet.opts -options_file ${OPTS}/methods/sph.opts -sph_dx 0.025 -t_end 0.05)
# Periodic boundaries on 1 and 2 ranks (Re = 1 Poiseuille, 0.5 s: the particles cross the ends): the same
# kinetic energy history to solver tolerance (measured 2e-9).
dcflow_test(mpi2_sph_periodic_ranks mpi2 ${DCTEST} ranks --dcflow ${DCFLOW} --mpiexec "${MPIRUN_STR}" --rtol 1e-6
            --out ${CMAKE_CURRENT_BINARY_DIR}/sph_periodic_ranks -- ${SPH_POIS} -gravity_x 8e-3 -t_end 0.5)
# Any ppe_ solver survives the re-partitions: GAMG on 2 ranks through 18 migrations that change the local sizes
# (before the fix the second migration ended the run: "Cannot change local size of Amat after use"), and with a
# hierarchy of the real matrices: 13 CG iterations at most (41, mean 27, when it kept the set-up placeholder's).
dcflow_test(mpi2_sph_ppe_gamg mpi2 ${DCTEST} run --dcflow ${DCFLOW} --mpiexec "${MPIRUN_STR}" -n 2
            --out ${CMAKE_CURRENT_BINARY_DIR}/sph_gamg --expect sph_migrations=5,1000
            --expect diag.ppe_iterations.max=1,20 -- ${SPH_DAM} -sph_dx 0.004 -t_end 0.05 -ppe_pc_type gamg)
# The solver recipe the ISPH sweep found fastest (solvers/ppe_bjacobi_icc.opts) runs and converges every step.
dcflow_test(mpi2_sph_ppe_icc mpi2 ${DCTEST} run --dcflow ${DCFLOW} --mpiexec "${MPIRUN_STR}" -n 2
            --out ${CMAKE_CURRENT_BINARY_DIR}/sph_icc --expect diag.ppe_iterations.max=1,499 -- ${SPH_LOCK}
            -options_file ${OPTS}/solvers/ppe_bjacobi_icc.opts -sph_dx 0.01 -t_end 1)
# Bit for bit on the same rank count with the default lists (rebuilt every 20 steps or when the skin needs it):
# the checkpoint holds each rank's particles in their order and the positions the lists were built at, and
# the restart builds the same lists; the restart at step 30 falls between two builds. With lists rebuilt every
# step too.
dcflow_test(restart_sph_n2 "mpi2;stability" ${DCTEST} restart --dcflow ${DCFLOW} --mpiexec "${MPIRUN_STR}" -n 2
            --steps 30 --rtol 0 --out ${CMAKE_CURRENT_BINARY_DIR}/restart_sph -- ${SPH_DAM} -sph_dx 0.004)
# With the preconditioner kept between steps (-sph_ppe_reuse_pc): the checkpoint carries the matrix it was built
# from, and the restart builds the same one from it.
dcflow_test(restart_sph_pc_reuse_n2 "mpi2;stability" ${DCTEST} restart --dcflow ${DCFLOW} --mpiexec "${MPIRUN_STR}"
            -n 2 --steps 30 --rtol 0 --out ${CMAKE_CURRENT_BINARY_DIR}/restart_sph_pc_reuse -- ${SPH_DAM} -sph_dx 0.004
            -sph_ppe_reuse_pc)
dcflow_test(restart_sph_every_step_n2 "mpi2;stability" ${DCTEST} restart --dcflow ${DCFLOW} --mpiexec
            "${MPIRUN_STR}" -n 2 --steps 30 --rtol 0 --out ${CMAKE_CURRENT_BINARY_DIR}/restart_sph_every -- ${SPH_DAM}
            -sph_dx 0.004 -sph_search_every 1)
# With the SGS model at the viscous step bound (the Poiseuille flow of verification_sph_sgs_poiseuille, nu_t up
# to 0.96 nu): the last step's eddy viscosity is in the checkpoint; without it the restarted run's first step
# was larger (x 1.7e-3 apart, relative, after 40 steps).
dcflow_test(restart_sph_sgs "mpi2;stability" ${DCTEST} restart --dcflow ${DCFLOW} --mpiexec "${MPIRUN_STR}" -n 2
            --steps 40 --rtol 0 --out ${CMAKE_CURRENT_BINARY_DIR}/restart_sph_sgs -- ${SPH_POIS} -sph_sgs smagorinsky
            -sph_sgs_cs 2 -gravity_x 0.4 -sph_search_every 1)
# The dam break with the SGS model and the log-law wall function restarts bit for bit too (its viscous bound does
# not bind there: this checks the wall function's path, not the checkpointed wall viscosity).
dcflow_test(restart_sph_wall_function "mpi2;stability" ${DCTEST} restart --dcflow ${DCFLOW} --mpiexec
            "${MPIRUN_STR}" -n 2 --steps 30 --rtol 0 --out ${CMAKE_CURRENT_BINARY_DIR}/restart_sph_wall_function --
            ${SPH_DAM} -sph_dx 0.004 -sph_search_every 1 -sph_sgs smagorinsky -sph_wall_function loglaw)
# The same with periodic ends (a Poiseuille start-up driven at 0.08 m/s^2: the fluid next to x = lx crosses it
# within the 80 steps).
dcflow_test(restart_sph_periodic "mpi2;stability" ${DCTEST} restart --dcflow ${DCFLOW} --mpiexec "${MPIRUN_STR}"
            -n 2 --steps 40 --rtol 0 --out ${CMAKE_CURRENT_BINARY_DIR}/restart_sph_periodic -- ${SPH_POIS}
            -gravity_x 0.08)
# The run's counters carry over a restart: the fixed step of cli_sph_skin_exceeded, broken at step 50 of 100
# (its steps outrun the skin from step ~47), reports the unbroken run's count (without them in the checkpoint the
# restarted run counted only its own).
dcflow_test(restart_sph_counters "mpi2;stability" ${DCTEST} restart --dcflow ${DCFLOW} --mpiexec "${MPIRUN_STR}" -n 2
            --steps 50 --rtol 0 --same sph_skin_exceeded --same-range 10,100
            --out ${CMAKE_CURRENT_BINARY_DIR}/restart_sph_counters -- ${SPH_DAM} -sph_dx 0.004 -dt 1.5e-3
            -sph_cfl_max 5 -sph_search_every 1)
dcflow_test(restart_sph_2to1 "mpi2;stability" ${DCTEST} restart --dcflow ${DCFLOW} --mpiexec "${MPIRUN_STR}" -n 2
            --n2 1 --steps 30 --rtol 1e-6 --out ${CMAKE_CURRENT_BINARY_DIR}/restart_sph21 -- ${SPH_DAM}
            -sph_dx 0.004)

# --- stability (issue 6's hard cases, ISPH) --------------------------------------------------------------------
# Dam break through the wall impact, the overturning wave and its plunge onto the bed, to t = 1.5 s (1 250
# particles): no NaN, no particle lost, no fluid particle ever beyond a wall (diag in_wall: the particle shifting
# may cover at most half a particle's distance to a wall), no spray (u_max <= 5 m/s: Ritter's front speed
# 2 sqrt(g H) is 2.8 m/s), the step under the Courant bound, the pressure peak finite. Measured:
# in_wall 0, u_max 3.43 m/s, p_max 1.5e4 Pa, Courant <= 0.23, 3 121 steps (with the top corners' wall
# blocks: 3.43 m/s, 1.19e4 Pa, 0.24, 3 109 steps). The pull clipped out of the pressure
# gradient (-sph_negative_pressure clip, the default with a void ambient) is what holds the plunge: with it kept,
# u_max reached 34 m/s at t = 1 s here, and the time step collapsed at dx 5 and 4.5 mm.
dcflow_test(stability_sph_dam_impact "stability;mpi2" ${DCTEST} run --dcflow ${DCFLOW} --mpiexec "${MPIRUN_STR}"
            -n 2 --out ${CMAKE_CURRENT_BINARY_DIR}/sph_impact --expect diag.mass_dense.relchange=0,1e-12
            --expect diag.in_wall.max=0,0 --expect diag.u_max.max=0,5 --expect diag.cfl.max=0,0.3
            --expect diag.p_max.max=0,1e5 --expect t=1.5,1.5 -- ${SPH_DAM} -sph_dx 0.004 -t_end 1.5)
# The retry of an adaptive step that fails on the Courant bound (-dt_retry, src/common/driver.cpp) under ISPH:
# -sph_cfl_max 0.15 below the step rule's 0.2, the dam break at dx = 8 mm to t = 0.2 s (measured 59 retries in
# 261 steps); the LES twin is stability_dt_retry. ~2 s.
dcflow_test(stability_sph_dt_retry "stability;mpi2" ${DCTEST} run --dcflow ${DCFLOW} --mpiexec "${MPIRUN_STR}"
            -n 2 --out ${CMAKE_CURRENT_BINARY_DIR}/sph_dt_retry --expect steps_retried=1,100000 --expect t=0.2,0.2
            -- ${SPH_DAM} -sph_dx 0.008 -t_end 0.2 -sph_cfl_max 0.15)
# The real saltwater lock exchange (1012/998, g = 9.81) to t/t0 = 20 (issue 6), dx = 1 cm, 2 ranks, through the
# front's impact on the end wall and the sloshing after it: no particle lost, the dense mass exact, no speed above
# 0.5 m/s (measured 0.17; the front moves at 0.074 m/s), the interior spacing without clumping or gaps (1st
# percentile >= 0.4, maximum <= 1.5; measured 0.50, 1.18; the minimum >= 0.02 dx against clumping only, measured
# 0.41, 0.067 at the interface pair of validation_lock_exchange_sph above before the top corners' wall blocks).
# u_max 0.175 m/s, 1 536 steps, 29 s.
dcflow_test(stability_sph_lock_t0_20 "stability;mpi2" ${DCTEST} run --dcflow ${DCFLOW} --mpiexec "${MPIRUN_STR}"
            -n 2 --out ${CMAKE_CURRENT_BINARY_DIR}/sph_lock20 --expect diag.t_over_t0.last=20,21
            --expect diag.mass_dense.relchange=0,1e-12 --expect diag.u_max.max=0,0.5 --expect diag.nn_min.min=0.02,1
            --expect diag.nn_p01.min=0.4,1 --expect diag.nn_max.max=1,1.5 -- ${SPH_LOCK} -sph_dx 0.01 -t_end 24.2)
# The real saltwater two-layer rest (scenes/stratified_rest.opts, 1012 under 998, g = 9.81) for 10 000 steps (issue
# 6), dx = 1 cm, 2 ranks, with the initial stratification's hydrostatic pressure taken out (-sph_buoyancy
# stratified, the default with an ambient fluid; stated here all the same): every particle is
# then force-free and stays at rest to round-off (measured u_max 0 over 10 036 steps, 35 s). This holds by
# construction, and checks the construction: the background profile's bins, the initial pressure and the outer
# wall layers' continuation must agree with the layers, or the rest moves. With -sph_buoyancy reduced (the ambient
# as the reference, the default before) it reaches 0.06-0.11 m/s within 10 s: eq. 8's gradient of the kinked p'
# is not the layers' buoyancy at the interface, which still shows in moving layered flows (the seiche below).
dcflow_test(stability_sph_rest_salt_1e4 "stability;mpi2" ${DCTEST} run --dcflow ${DCFLOW} --mpiexec "${MPIRUN_STR}"
            -n 2 --out ${CMAKE_CURRENT_BINARY_DIR}/sph_rest_salt --expect steps=10000,11000
            --expect diag.u_max.max=0,1e-9 --expect diag.mass_dense.relchange=0,1e-12 --
            -options_file ${OPTS}/scenes/stratified_rest.opts -options_file ${OPTS}/methods/sph.opts -sph_dx 0.01
            -sph_buoyancy stratified -t_end 224)
# Internal seiche (scenes/internal_seiche.opts, the LES test of tests/verification/flow.cmake), dx = 5 mm (3 200
# particles), 2 ranks, 41 s: the period within 10 % of linear theory (Lamb 1932: T = 10.59 s). Measured +3.77 %
# (with the top corners' wall blocks; +4.25 % without them, +4.92 % under the light phase's wave bound,
# +5.07 % earlier) with -sph_buoyancy stratified and
# -sph_pair_density mean (+6.1 % with the paper's pair coefficient; +8.4 % with
# -sph_buoyancy reduced; the LES 80 x 40 gets +1.5 %). The ISPH damps the
# swing to 1/5 in 2.5 periods (the LES keeps it): the shifting that keeps the particles ordered also diffuses the
# interface (without it, -13.6 % and irregular). With the buoyancy halved in src/sph/gravity.cpp: +52 %.
dcflow_test(verification_seiche_sph "verification;mpi2" ${DCFLOW_PYTHON}
            ${CMAKE_CURRENT_SOURCE_DIR}/verification/check_seiche.py ${DCFLOW} "${MPIRUN_STR}"
            ${CMAKE_CURRENT_BINARY_DIR}/seiche_sph -n 2 --tol 0.10 -- -options_file ${OPTS}/scenes/internal_seiche.opts
            -options_file ${OPTS}/methods/sph.opts -sph_dx 0.005 -sph_buoyancy stratified -output_every 0.25)
# The top corners of a closed box: each holds its 3 x 3 block of wall particles, as the bottom ones
# do, so no fluid particle is driven into a top corner. The saltwater seiche (dx 5 mm) to t = 2 s: the wall guard
# puts no particle back (measured 0 in 180 steps, 2 s; without the corner blocks 406, about two a step from the
# start: the particle in each top corner, a quarter of its support empty, pushed into it at up to 0.4 m/s) and the
# box has (80 + 6) x (40 + 6) - 80 x 40 = 756 wall particles (738 without the blocks).
dcflow_test(verification_sph_closed_corners "verification;mpi2" ${DCTEST} run --dcflow ${DCFLOW}
            --mpiexec "${MPIRUN_STR}" -n 2 --out ${CMAKE_CURRENT_BINARY_DIR}/sph_corners
            --expect sph_wall_crossings=0,0 --expect wall_particles=756,756 --
            -options_file ${OPTS}/scenes/internal_seiche.opts -options_file ${OPTS}/methods/sph.opts -sph_dx 0.005
            -t_end 2)
# The same seiche at the density ratio 10 (1000 under 100, g' = 88 m/s^2; linear theory T = 0.977 s, Lamb 1932 art.
# 231), dx = 5 mm, 2 ranks, two periods, at Courant 0.1 (half sph.opts's). With the pair's mean density at the
# interface (-sph_pair_density mean, the default) measured +4.81 % (2 892 steps, 46 s).
# At sph.opts's Courant 0.2 the light phase's noise gains energy until the step collapses (t = 0.92 s; at 0.19 /
# 0.21: 1.09 / 0.85 s; 0.15 runs through at +9.05 %): until the top corners' wall blocks the particle
# put back in each top corner every step took that energy out, and Courant 0.2 gave +2.59 %. The period moves
# with the shifting (A = 1 / 4: -4.14 / +8.42 %) and with the step through the residual's removal
# (bench/results/seiche_ratio10_shift.md, seiche_ratio10_residual*.md). With the paper's eq. 7 coefficient
# 8 m_b / (rho_a + rho_b)^2 and eq. 8's 1 / rho_a (-sph_pair_density paper) the step collapses at step 15 (at
# Courant 0.1; step 12 at 0.2 before the corner blocks). Like the saltwater seiche it did not converge with dx
# under the default residual removal (8 mm: -10.4 %, 4 mm: +23 %, before the corner blocks; bench/README): the
# bound holds this resolution.
dcflow_test(verification_seiche_sph_ratio10 "verification;mpi2" ${DCFLOW_PYTHON}
            ${CMAKE_CURRENT_SOURCE_DIR}/verification/check_seiche.py ${DCFLOW} "${MPIRUN_STR}"
            ${CMAKE_CURRENT_BINARY_DIR}/seiche_sph10 -n 2 --tol 0.05 -- -options_file ${OPTS}/scenes/internal_seiche.opts
            -options_file ${OPTS}/methods/sph.opts -sph_dx 0.005 -dense_rho 1000 -ambient_rho 100 -output_every 0.025
            -t_end 2 -sph_cfl 0.1)
# The seiche of water under air (density ratio 1000, -ambient_rho 1), dx 1 cm, 2 ranks, with methods/sph_large_ratio.opts
# (g on every particle, no shifting, Courant 0.1): measured -4.58 % from Lamb's period to t = 1.6 s, 1 308 steps,
# 7.2 s (with the top corners' wall blocks; -3.80 % without them, and at Courant 0.2 / 0.05 / 0.025:
# -4.92 / -4.43 / -3.60 %, the measure's scatter on 800 particles; bench/results/seiche_ratio1000_cfl.md). Before the heavy fluid's wave bound -3.96 % in
# ~100 s at a 30x shorter step. Fails (measured
# on 1 rank) with sph.opts alone (the step collapses at t = 0.41 s), with shifting kept (collapse at 0.59 s), with
# the stratified buoyancy kept (no wave) and with -sph_pair_density paper (step 2).
dcflow_test(verification_seiche_sph_ratio1000 "verification;mpi2" ${DCFLOW_PYTHON}
            ${CMAKE_CURRENT_SOURCE_DIR}/verification/check_seiche.py ${DCFLOW} "${MPIRUN_STR}"
            ${CMAKE_CURRENT_BINARY_DIR}/seiche_sph1000 -n 2 --tol 0.05 -- -options_file ${OPTS}/scenes/internal_seiche.opts
            -options_file ${OPTS}/methods/sph.opts -options_file ${OPTS}/methods/sph_large_ratio.opts -sph_dx 0.01
            -dense_rho 1000 -ambient_rho 1 -output_every 0.025 -t_end 1.6)
# The dam break as the scene gives it, water under air particles (1000 / 1.2), dx 5 mm (9 600 particles), 2 ranks,
# to t = 0.25 s with methods/sph_large_ratio.opts: 6.50 % (6.47 % before the top corners' wall blocks) from Martin & Moyce over 15 points in 675 steps, 21 s
# (1 rank to t = 0.4 s through the wall impact: 1 252 steps, u_max 3.3 m/s, p_max 2.1e3 Pa against
# rho g H = 2.0e3, no particle in a wall). Under the light phase's wave bound before: 7.10 % in 7 772 steps, 258 s.
# Fails without the file's -sph_residual_time 1e-3: the step collapses at t = 0.149 s (under the old bound at
# 0.2126 s), blown up by an entrained air particle in the water's pressure noise.
dcflow_test(validation_dam_break_sph_air "validation;mpi2" ${DCFLOW_PYTHON}
            ${CMAKE_CURRENT_SOURCE_DIR}/validation/check_dam_break.py ${DCFLOW} "${MPIRUN_STR}"
            ${CMAKE_CURRENT_BINARY_DIR}/dam_sph_air -n 2 --max-error 0.10 -- -options_file ${OPTS}/scenes/dam_break.opts
            -options_file ${OPTS}/methods/sph.opts -options_file ${OPTS}/methods/sph_large_ratio.opts -sph_dx 0.005)
# The one-line warning at a density ratio >= 30 under gravity without methods/sph_large_ratio.opts, and none with it
# (two steps each).
set(SPH_AIR -options_file ${OPTS}/scenes/internal_seiche.opts -options_file ${OPTS}/methods/sph.opts -sph_dx 0.02
    -dense_rho 1000 -ambient_rho 1 -t_end 3e-4)
dcflow_test(cli_sph_large_ratio_warning cli ${MPIRUN} -n 1 ${DCFLOW} ${SPH_AIR} -sph_ambient particles
            -output_dir ${CMAKE_CURRENT_BINARY_DIR}/cli_sph_large_ratio_warning -output_overwrite)
set_tests_properties(cli_sph_large_ratio_warning PROPERTIES PASS_REGULAR_EXPRESSION
                     "warning: density ratio 1000 under gravity with -sph_buoyancy stratified -sph_shift 2:")
dcflow_test(cli_sph_large_ratio_quiet cli ${MPIRUN} -n 1 ${DCFLOW} ${SPH_AIR} -options_file
            ${OPTS}/methods/sph_large_ratio.opts -output_dir ${CMAKE_CURRENT_BINARY_DIR}/cli_sph_large_ratio_quiet -output_overwrite)
set_tests_properties(cli_sph_large_ratio_quiet PROPERTIES FAIL_REGULAR_EXPRESSION "warning: density ratio")
# sph.opts alone carries the gas above the liquid as a void (-sph_ambient auto), and says so.
dcflow_test(cli_sph_ambient_auto cli ${MPIRUN} -n 1 ${DCFLOW} ${SPH_AIR}
            -output_dir ${CMAKE_CURRENT_BINARY_DIR}/cli_sph_ambient_auto -output_overwrite)
set_tests_properties(cli_sph_ambient_auto PROPERTIES PASS_REGULAR_EXPRESSION
                     "-sph_ambient auto: the ISPH carries the ambient \\(density ratio 1000\\) as a void"
                     FAIL_REGULAR_EXPRESSION "warning: density ratio")
cli_error(sph_pair_density_unknown 1 "Unknown option harmonic for -sph_pair_density" ${SPH_LOCK} -sph_pair_density harmonic)
# The oscillating drop (scenes/oscillating_drop.opts, R = 0.2, sigma = 1) at Basilisk's density ratio 1000 (outside
# 0.001), dx = 0.02 (R/10), 2 ranks, two periods: the n = 2 period against Lamb's (1932, art. 275, 2D form; 0.2295
# s). Measured +3.48 % (with the top corners' wall blocks; +3.02 % without them; +4.50 % on 1 rank to t = 0.8 s; R/15: +2.41 %; the VOF 64 x 64: +1.37 %); with -sph_pair_density paper a CFL
# blow-up at step 2 (Courant 49).
dcflow_test(verification_sph_oscillating_drop_ratio1000 "verification;mpi2" ${DCFLOW_PYTHON}
            ${CMAKE_CURRENT_SOURCE_DIR}/verification/check_oscillating_drop.py ${DCFLOW} "${MPIRUN_STR}"
            ${CMAKE_CURRENT_BINARY_DIR}/sph_oscillating_drop -n 2 --period-tol 0.10 --
            -options_file ${OPTS}/scenes/oscillating_drop.opts -options_file ${OPTS}/methods/sph.opts -sph_dx 0.02
            -ambient_rho 0.001 -t_end 0.55 -output_every 0.005)
# A fixed step far above the limit is caught within a few steps with the clean error (and a checkpoint).
dcflow_test(stability_sph_dt_above_limit "cli;stability" ${DCTEST} error --code 2 --match "CFL blow-up"
            --out ${CMAKE_CURRENT_BINARY_DIR}/sph_dt -- ${MPIRUN} -n 2 ${DCFLOW} ${SPH_DAM} -sph_dx 0.004 -dt 5e-3
            -output_dir ${CMAKE_CURRENT_BINARY_DIR}/sph_dt)

# --- output: particle snapshots with an XDMF index (Polyvertex) that names datasets that exist ------------------
dcflow_test(output_sph_run mpi2 ${DCTEST} run --dcflow ${DCFLOW} --mpiexec "${MPIRUN_STR}" -n 2
            --out ${CMAKE_CURRENT_BINARY_DIR}/output_sph -- ${SPH_DAM} -sph_dx 0.004 -t_end 0.05
            -output_every 0.01)
dcflow_test(output_sph_xdmf unit ${DCTEST} xdmf ${CMAKE_CURRENT_BINARY_DIR}/output_sph --metadata)
# The particles in ParaView under both readers (pvbatch; the dam break's 0.8 x 0.3 m box holds the fluid ones):
# counts, arrays, velocity as 3 components, times (issue 33: the Xdmf3 reader crashed on GeometryType X_Y).
dcflow_test(output_sph_paraview unit ${DCTEST} paraview ${CMAKE_CURRENT_BINARY_DIR}/output_sph --lx 0.8 --ly 0.3)
set_tests_properties(output_sph_run PROPERTIES FIXTURES_SETUP sph_output)
set_tests_properties(output_sph_xdmf output_sph_paraview PROPERTIES FIXTURES_REQUIRED sph_output)
set_tests_properties(output_sph_paraview PROPERTIES SKIP_RETURN_CODE 77)
# A run stopped by -max_steps writes the stopped step's row to diagnostics.csv beside its checkpoint (rows every 5 s
# here, so only step 0 and the stop's): the last row is step 5, not step 0 (a row only
# on the -diagnostics_every cadence), which check_ppe.py's one-step runs need.
dcflow_test(output_max_steps_row mpi2 ${DCTEST} run --dcflow ${DCFLOW} --mpiexec "${MPIRUN_STR}" -n 2 --exit 3
            --out ${CMAKE_CURRENT_BINARY_DIR}/output_max_steps_row --expect diag.step.last=5,5 -- ${SPH_LOCK}
            -sph_dx 0.02 -max_steps 5 -diagnostics_every 5)
# The last steps to t_end are two halves of the remainder, not a full step and a sliver: the lock exchange at dx 1 cm
# to t = 3.739 s ends on 2 x 7.99e-3 s after steps of 1.58e-2 s, p_max 35.6 Pa as in the steps before (36.4). A last
# step of 2.06e-4 s, whose pressure removes the residual divergence over it, gave p_max 211 Pa
# (src/common/driver.cpp). 238 steps, ~4 s.
dcflow_test(stability_last_step stability ${DCTEST} run --dcflow ${DCFLOW} --mpiexec "${MPIRUN_STR}" -n 2
            --out ${CMAKE_CURRENT_BINARY_DIR}/stability_last_step --expect diag.dt.last=5e-3,1
            --expect diag.p_max.last=0,60 -- ${SPH_LOCK} -sph_dx 0.01 -t_end 3.739)
# An open top's side walls (-bc_top open: the generator raises them to 1.5 times the box height). The dam break
# (dx 5 mm, void above) to t = 0.65 s, 2 ranks: the surge runs up the far wall above the box (to y = 0.41 m in a
# box 0.3 m high, below the side walls' 0.45 m; it reaches them by t = 0.75 s); no fluid particle stands outside
# the side walls in any snapshot, and the box has (160 + 6) x 3 + 2 x 3 x 90 = 1 038 wall particles. With side
# walls only as high as the box the count fails (858); the water stays inside the wall line even then, to this
# time (the wall guard reflects at the line: the same highest particle to four digits).
dcflow_test(verification_sph_open_top "verification;mpi2" ${DCFLOW_PYTHON}
            ${CMAKE_CURRENT_SOURCE_DIR}/sph/check_open_top.py ${DCFLOW} "${MPIRUN_STR}"
            ${CMAKE_CURRENT_BINARY_DIR}/sph_open_top -n 2 --lx 0.8 --ly 0.3 --walls 1038 -- -options_file
            ${OPTS}/scenes/dam_break.opts -options_file ${OPTS}/methods/sph.opts -ambient_rho 0 -bc_top open
            -sph_dx 0.005 -t_end 0.65 -output_every 0.05)
