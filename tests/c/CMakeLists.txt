# C tests: each program asserts its own figures and exits non-zero on failure.
set(SPAM_MPIEXEC ${MPIEXEC_EXECUTABLE} --oversubscribe)
set(SPAM_SCENES ${CMAKE_SOURCE_DIR}/share/scenes)

function(spam_c_test name)
  add_executable(${name} ${name}.c)
  target_link_libraries(${name} PRIVATE spam)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/libspam/src)
endfunction()

function(spam_add_test testname ranks exe)
  # scene files name each other relative to the project root, where users run them too
  add_test(NAME ${testname} COMMAND ${SPAM_MPIEXEC} -n ${ranks} $<TARGET_FILE:${exe}> ${ARGN} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(${testname} PROPERTIES ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1" PROCESSORS ${ranks})
endfunction()

spam_c_test(test_kernels)
spam_add_test(kernels 1 test_kernels)
spam_c_test(test_linearised)
spam_add_test(linearised 1 test_linearised)

spam_c_test(test_lattice_density)
spam_add_test(lattice_density 1 test_lattice_density)
spam_add_test(lattice_density_mpi2 2 test_lattice_density)
spam_add_test(lattice_density_mpi4 4 test_lattice_density)

# Scenes and their figures, with the bands they must fall in.
spam_c_test(check_figures)
set(P36 -options_file ${SPAM_SCENES}/periodic36.opts)
# periodic36: E conserved by the equations, so its drift measures RK4 alone; momentum conserved pair by pair;
# the internal energy fluctuates by ~3% (the seed) without drift (a linear fit moves it < 4% over the run); its
# mean's error comes from the measured autocorrelation time (the statistics module).
spam_add_test(periodic36 1 check_figures ${P36}
  -check "energy_drift_rel<=1e-8,momentum_max<=1e-12,internal_energy_rms_rel>=0.01,internal_energy_rms_rel<=0.06,internal_energy_drift_rel<=0.04,internal_energy_drift_rel>=-0.04,internal_energy_mean_err>=1e-4,internal_energy_mean_err<=0.01,internal_energy_tau>=0.05,internal_energy_tau<=20")
spam_add_test(periodic36_h25 1 check_figures -options_file ${SPAM_SCENES}/periodic36_h25.opts
  -check "energy_drift_rel<=1e-8,momentum_max<=1e-12,internal_energy_rms_rel<=0.06,internal_energy_drift_rel<=0.04,internal_energy_drift_rel>=-0.04")
# isomorph: the isentropic fluid and MD with phi = w follow the same trajectory (seed section 5)
spam_add_test(isomorph 1 check_figures -options_file ${SPAM_SCENES}/isomorph.opts -ts_max_steps 400
  -check "isomorph_max_position_diff<=1e-10,isomorph_steps_within_tol>=200")
spam_add_test(isomorph_mass 1 check_figures -options_file ${SPAM_SCENES}/isomorph.opts -ts_max_steps 400 -spam_mass 0.7
  -check "isomorph_max_position_diff<=1e-10,isomorph_steps_within_tol>=200")
# chaos: a 1e-12 offset reaches order one within the run, for both internal-energy choices (DESIGN.md)
spam_add_test(chaos36 1 check_figures -options_file ${SPAM_SCENES}/chaos36.opts -ts_max_steps 6000
  -check "chaos_steps_to_unity>=100,chaos_steps_to_unity<=6000")
# lyapunov16: the seed's 16-particle ideal gas with all 80 tangent vectors, a short run (t = 30, sums from t = 10);
# tests/python/test_lyapunov.py checks pairing, the sum against tr J, the twin and 2 ranks
spam_add_test(lyapunov16 1 check_figures -options_file ${SPAM_SCENES}/lyapunov16.opts -ts_max_steps 600
  -check "lyapunov_vectors>=80,lyapunov_vectors<=80,lyapunov_max>=0.2,lyapunov_max<=0.45,kaplan_yorke_dimension>=79,ks_entropy>=2,ks_entropy<=8,energy_drift_rel<=1e-7")
spam_add_test(lyapunov16_mpi2 2 check_figures -options_file ${SPAM_SCENES}/lyapunov16.opts -ts_max_steps 600
  -check "lyapunov_max>=0.2,lyapunov_max<=0.45,kaplan_yorke_dimension>=79")
# the exact Jacobian-vector product against the centred difference of the RHS at every RHS evaluation of a
# 20-step run, random tangent directions, jittered states (test hook -spam_lyapunov_jvp_check): the relative
# difference is the difference's own error, O(eps^2) + O(1e-16/eps) at eps = 1e-6 (measured 5e-11 to 2e-9);
# inviscid gas with each kernel and energy-free EOS, 3D, MD atoms (quartic, kernel potential), the hybrid with
# unequal masses, fluid between walls, viscous and conducting (both pair densities, walls, the hybrid); 1 and 2 ranks
set(JVPCHECK -spam_lyapunov 6 -spam_lyapunov_jvp_check -ts_max_steps 20 -check "lyapunov_jvp_check_err<=1e-7,lyapunov_jvp_exact>=1")
set(JVPGAS ${P36} -spam_lattice_jitter 0.2)
foreach(n 1 2)
  spam_add_test(jvp_check_lyapunov16_n${n} ${n} check_figures -options_file ${SPAM_SCENES}/lyapunov16.opts ${JVPCHECK})
  spam_add_test(jvp_check_hybrid_n${n} ${n} check_figures -options_file ${SPAM_SCENES}/hybrid_periodic.opts -spam_eta 0 -spam_kappa 0 -spam_mass_atom 2 ${JVPCHECK})
  spam_add_test(jvp_check_walls_n${n} ${n} check_figures -options_file ${SPAM_SCENES}/heatflow.opts -spam_eta 0 -spam_kappa 0 ${JVPCHECK})
  spam_add_test(jvp_check_heatflow_n${n} ${n} check_figures -options_file ${SPAM_SCENES}/heatflow.opts ${JVPCHECK})
endforeach()
spam_add_test(jvp_check_transport 1 check_figures ${JVPGAS} -spam_eta 0.3 -spam_eta_v 0.2 -spam_kappa 0.5 ${JVPCHECK})
spam_add_test(jvp_check_transport_arithmetic 1 check_figures ${JVPGAS} -spam_eta 0.3 -spam_kappa 0.5 -spam_rho_mean arithmetic ${JVPCHECK})
spam_add_test(jvp_check_hybrid_transport_n2 2 check_figures -options_file ${SPAM_SCENES}/hybrid_periodic.opts -spam_mass_atom 2 ${JVPCHECK})
spam_add_test(jvp_check_monaghan 1 check_figures ${JVPGAS} -spam_kernel monaghan ${JVPCHECK})
spam_add_test(jvp_check_cusp_rho2m1 1 check_figures ${JVPGAS} -spam_kernel cusp -spam_eos rho2m1 ${JVPCHECK})
spam_add_test(jvp_check_isentropic 1 check_figures ${JVPGAS} -spam_eos isentropic ${JVPCHECK})
spam_add_test(jvp_check_3d 1 check_figures ${JVPGAS} -spam_dim 3 -spam_lattice_n 4,4,4 -spam_h 1.8 ${JVPCHECK})
spam_add_test(jvp_check_md_quartic 1 check_figures ${JVPGAS} -spam_model md -spam_potential quartic -spam_potential_sigma 1.5 -spam_potential_eps 0.01 ${JVPCHECK})
spam_add_test(jvp_check_md_kernel_n2 2 check_figures ${JVPGAS} -spam_model md -spam_potential kernel ${JVPCHECK})
# two atom species with their own pair potentials (-spam_types): the product takes each pair's potential
spam_add_test(jvp_check_binary_md 1 check_figures -options_file ${SPAM_SCENES}/binary_md.opts ${JVPCHECK})
spam_add_test(chaos36_e1 1 check_figures -options_file ${SPAM_SCENES}/chaos36.opts -ts_max_steps 6000 -spam_e0 1
  -check "chaos_steps_to_unity>=100,chaos_steps_to_unity<=6000")

# A hot periodic36 gas (e0 1, kinetic energy 36) jumps past half the default skin within one step right after a
# rebuild (the old code stopped after 82-603 steps): the skin grows and the run goes on, E drifting as RK4's does
foreach(seed 0 1 2)
  add_test(NAME periodic36_hot_seed${seed} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hot_skin.sh $<TARGET_FILE:spam_driver> ${SPAM_SCENES}/periodic36.opts ${seed} ${CMAKE_CURRENT_BINARY_DIR}/hot_seed${seed}.json)
endforeach()

# The twin's database is a copy of (name, value) pairs: a value with blanks stays one value, not options of the twin
# (text re-read gave chaos_separation_final 11.08 here); the figure of the plain name, to ten digits
spam_add_test(chaos36_value_with_blanks 1 check_figures -options_file ${SPAM_SCENES}/chaos36.opts -ts_max_steps 300 -spam_name "a -spam_h 2.5"
  -check "chaos_separation_final>=9.329588e-12,chaos_separation_final<=9.329589e-12")

# A negative internal energy of the ideal gas (a long step of a hot, nearly cold gas) is a state the EOS cannot
# hold: the run stops as unstable, reason 5, naming the particle and its e; the driver exits 3, its summary written
spam_add_test(ideal_negative_e 1 check_figures ${P36} -spam_e0 1e-2 -spam_kinetic_energy 36 -ts_dt 0.5 -ts_max_steps 100
  -check "unstable>=1,unstable_reason>=5,unstable_reason<=5,unstable_particle>=0,unstable_e<=0")
set_tests_properties(ideal_negative_e PROPERTIES PASS_REGULAR_EXPRESSION "-spam_eos ideal: particle [0-9]+ has internal energy e = -[0-9.e-]+ at density" FAIL_REGULAR_EXPRESSION "FAILED|bounds failed")
add_test(NAME unstable_exit_status COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/unstable_status.sh ${CMAKE_CURRENT_BINARY_DIR}/unstable_status.json "UNSTABLE at step [0-9]+: a density and energy"
  -- $<TARGET_FILE:spam_driver> ${P36} -spam_e0 1e-2 -spam_kinetic_energy 36 -ts_dt 0.5 -ts_max_steps 100 WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})

# Bad input: an error naming the option, a non-zero exit, no output file.
set(BAD ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.sh)
function(spam_bad name pattern)
  # output paths of its own: tests run in parallel, and each checks that its files are not left behind; a test
  # that names one of them itself keeps its own (an option given twice on the command line is an error)
  set(paths)
  foreach(opt_ext "-spam_summary;json" "-spam_output;h5" "-spam_output_xyz;xyz")
    list(GET opt_ext 0 opt)
    list(GET opt_ext 1 ext)
    list(FIND ARGN ${opt} given)
    if(given EQUAL -1)
      list(APPEND paths ${opt} ${CMAKE_CURRENT_BINARY_DIR}/bad_${name}.${ext})
    endif()
  endforeach()
  add_test(NAME bad_${name} COMMAND ${BAD} "${pattern}" -- $<TARGET_FILE:spam_driver> ${P36} ${paths} ${ARGN} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
endfunction()
spam_bad(gravity_components "-spam_gravity takes 2 components" -spam_gravity 0,-1,0)
spam_bad(kernel "Unknown weight function -spam_kernel foo: use lucy, cusp or monaghan" -spam_kernel foo)
spam_bad(lyapunov_leapfrog "-spam_lyapunov integrates the tangent vectors with the state, which -ts_type leapfrog" -spam_lyapunov 2 -ts_type leapfrog)
spam_bad(lyapunov_range "-spam_lyapunov 181 exceeds the phase-space dimension 180" -spam_lyapunov 181)
spam_bad(lyapunov_jvp_eos "-spam_lyapunov_jvp exact: -spam_eos tait provides no linearisation (d(P/rho^2)/drho and d(P/rho^2)/de; the equations of state with one: ideal, isentropic and rho2m1)" -spam_lyapunov 1 -spam_eos tait)
spam_bad(lyapunov_jvp_term "-spam_lyapunov_jvp exact: the term artvisc provides no linearisation" -spam_lyapunov 1 -spam_artvisc_alpha 1)
spam_bad(lyapunov_jvp_value "Unknown option foo for -spam_lyapunov_jvp" -spam_lyapunov 1 -spam_lyapunov_jvp foo)
spam_bad(ensemble_one "-spam_ensemble takes 0 (one run) or a member count >= 2" -spam_ensemble 1)
spam_bad(lyapunov_trace_check "-spam_lyapunov_trace_check: the sweep forms no tr J for this run: the term artvisc" -spam_lyapunov 1 -spam_lyapunov_jvp fd -spam_lyapunov_trace_check -spam_artvisc_alpha 1)
spam_bad(ensemble_groups "-spam_ensemble_groups takes 0 (automatic) or 1 to 1" -spam_ensemble 2 -spam_ensemble_groups 2)
spam_bad(eos "Unknown equation of state -spam_eos foo: use ideal, isentropic, rho2m1, dense, tait or gamma" -spam_eos foo)
spam_bad(scene "Unknown scene -spam_scene foo: use lattice, channel, tube or particles" -spam_scene foo)
spam_bad(model "-spam_model" -spam_model foo)
spam_bad(potential "Unknown pair potential -spam_potential foo: use kernel or quartic" -spam_potential foo -spam_model md)
spam_bad(h_zero "-spam_h" -spam_h 0)
spam_bad(h_negative "-spam_h" -spam_h -1)
spam_bad(box_narrow "narrower than 2h" -spam_h 3.5)
spam_bad(no_particles "-spam_lattice_n" -spam_lattice_n 0,6)
spam_bad(mass "-spam_mass" -spam_mass 0)
spam_bad(skin "-spam_skin" -spam_skin -0.1)
spam_bad(dim "-spam_dim" -spam_dim 4)
spam_bad(twin "-spam_twin" -spam_twin foo)
spam_bad(isomorph_eos "-spam_eos isentropic" -spam_twin isomorph)
spam_bad(artvisc_alpha "-spam_artvisc_alpha must be finite and >= 0" -spam_artvisc_alpha -1)
spam_bad(artvisc_beta "-spam_artvisc_beta must be finite and >= 0" -spam_artvisc_beta nan)
spam_bad(artvisc_leapfrog "the artificial viscosity" -spam_eos isentropic -spam_artvisc_alpha 1 -ts_type leapfrog)
spam_bad(artvisc_stoermer4 "the artificial viscosity" -spam_eos isentropic -spam_artvisc_beta 1 -ts_type stoermer4)
spam_bad(artvisc_transport "acts in the inviscid equations only" -spam_artvisc_alpha 1 -spam_eta 1)
spam_bad(gamma "-spam_eos_gamma_gamma must be finite and > 1" -spam_eos gamma -spam_eos_gamma_gamma 1)
# The bad-input corpus (tests/c/bad_input.txt, ~100 cases): each a non-zero exit, not a signal nor a hang, a message
# naming the option, no file left in its output directory
add_test(NAME bad_input_corpus COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.sh $<TARGET_FILE:spam_driver> ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.txt 60)
set_tests_properties(bad_input_corpus PROPERTIES TIMEOUT 900 ENVIRONMENT "MPIEXEC=${MPIEXEC_EXECUTABLE}")
# A short fixed-seed fuzz (share/tools/fuzz.py): 60 random option sets, none a crash, a hang, or an error naming no option
add_test(NAME fuzz_short COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/share/tools/fuzz.py --spam $<TARGET_FILE:spam_driver> --cases 60 --seed 15 --timeout 60 --jobs 2 --quiet)
set_tests_properties(fuzz_short PROPERTIES TIMEOUT 300 PROCESSORS 2)
# output paths are checked at set-up, before the first step (couette would run for seconds first)
spam_bad(summary_dir_missing "Cannot write the summary -spam_summary /nonexistent/dir/s.json" -spam_summary /nonexistent/dir/s.json)
# (a run of 10^8 steps: only a check before the first step ends it within the timeout, however slow MPI starts)
add_test(NAME bad_summary_before_steps COMMAND ${BAD} "Cannot write the summary -spam_summary /nonexistent/dir/s.json" -- timeout 120 $<TARGET_FILE:spam_driver> -options_file ${SPAM_SCENES}/couette.opts -ts_max_steps 100000000 -spam_summary /nonexistent/dir/s.json WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
# an earlier run's summary and output of the same names are gone once a run has started: a killed run leaves none
add_test(NAME stale_output COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/stale_output.sh $<TARGET_FILE:spam_driver> ${SPAM_SCENES})
# the summary of a 2-rank run: every rank takes part in its collective parts
spam_add_test(summary_mpi2 2 check_figures ${P36} -ts_max_steps 20 -spam_summary ${CMAKE_CURRENT_BINARY_DIR}/summary_mpi2.json -check "steps>=20")
spam_bad(lattice_overflow "-spam_lattice_n asks for 4.29503e+09 particles" -spam_lattice_n 65536,65537)
spam_bad(h_tiny "-spam_h 1e-300" -spam_h 1e-300)
spam_bad(h_nan "-spam_h" -spam_h nan)
spam_bad(ts_dt_zero "-ts_dt must be positive" -ts_dt 0)
spam_bad(ts_max_steps_negative "-ts_max_steps takes a step count >= 0" -ts_max_steps -1)
spam_bad(ts_max_time_negative "-ts_max_time must be positive" -ts_max_time -1)
spam_bad(mass_inf "-spam_mass: 'inf' is not a finite number" -spam_mass inf)

# Options that catch mistakes: spam's reader of options files (includes relative to the including file, cycles,
# a value given twice in one file), options nothing read, one line naming the option, -help without a run.
set(OPTS ${CMAKE_CURRENT_SOURCE_DIR}/options)
spam_bad(options_cycle "include each other in a cycle" -options_file ${OPTS}/cycle_a.opts)
spam_bad(options_self "self.opts -> " -options_file ${OPTS}/self.opts)
spam_bad(options_duplicate "-spam_h is given twice in ${OPTS}/duplicate.opts, on lines 2 and 4" -options_file ${OPTS}/duplicate.opts)
spam_bad(options_missing_include "included by -options_file on line 2 of" -options_file ${OPTS}/missing_include.opts)
spam_bad(misspelled "-spam_hh is given but nothing read it" -spam_hh 2)
spam_bad(h_not_real "spam: -spam_h: 'abc' is not a real number" -spam_h abc)
set_tests_properties(bad_misspelled bad_h_not_real PROPERTIES ENVIRONMENT "EXPECT_LINES=1")
spam_bad(lattice_n_count "-spam_lattice_n takes 2 counts, one per dimension" -spam_lattice_n 10)
add_test(NAME bad_channel_narrow COMMAND ${BAD} "is narrower than 2h" -- $<TARGET_FILE:spam_driver> -options_file ${SPAM_SCENES}/couette.opts -spam_h 8
  -spam_summary ${CMAKE_CURRENT_BINARY_DIR}/bad_channel_narrow.json WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
# an option a scene file sets and this variant does not read is a warning, not an error
add_test(NAME unused_from_file_warns COMMAND $<TARGET_FILE:spam_driver> -options_file ${SPAM_SCENES}/periodic36.opts -ts_type leapfrog -spam_eos isentropic -ts_max_steps 5 WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(unused_from_file_warns PROPERTIES PASS_REGULAR_EXPRESSION "spam: warning: -ts_rk_type 4 is set by an options file but nothing read it")
# ... and a misspelled command-line option runs with -spam_unused warn
add_test(NAME unused_warn COMMAND $<TARGET_FILE:spam_driver> ${P36} -spam_hh 2 -spam_unused warn -ts_max_steps 5 WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(unused_warn PROPERTIES PASS_REGULAR_EXPRESSION "spam: warning: -spam_hh 2 is set but nothing read it")
# scenes that include others, by absolute path from another directory: the figures of a run from the root
add_test(NAME scene_from_elsewhere COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/same_figures_elsewhere.sh $<TARGET_FILE:spam_driver> ${CMAKE_SOURCE_DIR} ${SPAM_SCENES}/chaos36.opts -ts_max_steps 300)
add_test(NAME scene_nested_from_elsewhere COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/same_figures_elsewhere.sh $<TARGET_FILE:spam_driver> ${CMAKE_SOURCE_DIR} ${OPTS}/nested/chaos_nested.opts -ts_max_steps 300)
add_test(NAME help COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_help.sh $<TARGET_FILE:spam_driver> ${CMAKE_CURRENT_BINARY_DIR}/help.json ${P36} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
spam_bad(output_xyz_name "-spam_output_xyz ${CMAKE_CURRENT_BINARY_DIR}/bad_output_xyz_name.txt: the extended-XYZ file's name must end in .xyz or .extxyz" -spam_output_xyz ${CMAKE_CURRENT_BINARY_DIR}/bad_output_xyz_name.txt)
set(TUBE -options_file ${SPAM_SCENES}/shocktube.opts)
function(spam_bad_tube name pattern)
  add_test(NAME bad_${name} COMMAND ${BAD} "${pattern}" -- $<TARGET_FILE:spam_driver> ${TUBE} -spam_summary ${CMAKE_CURRENT_BINARY_DIR}/bad_${name}.json -spam_output ${CMAKE_CURRENT_BINARY_DIR}/bad_${name}.h5 ${ARGN} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
endfunction()
spam_bad_tube(tube_n "-spam_tube_n 100 puts 12.5" -spam_tube_n 100)
spam_bad_tube(tube_mass "drop -spam_mass" -spam_mass 1)
spam_bad_tube(tube_dim "use -spam_dim 1" -spam_dim 2)
spam_bad_tube(tube_state "-spam_tube_left and -spam_tube_right take rho,P" -spam_tube_left 1)
spam_bad_tube(tube_eos "does not depend on e: use -spam_eos ideal, dense or gamma (the equations of state whose pressure does)" -spam_eos isentropic)

# Monaghan's artificial viscosity: pair symmetry and conservation on random pairs (SWIFT's testSymmetry);
# the shock tube with it conserves energy (RK4 alone: ~1e-8 at 100 steps) and momentum, on 1 and 2 ranks alike.
spam_c_test(test_artvisc)
spam_add_test(artvisc_pairs 1 test_artvisc)
spam_add_test(shocktube 1 check_figures ${TUBE} -check "energy_drift_rel<=1e-6,momentum_max<=1e-12,unstable<=0")

# Parallel runs agree with the serial run to rounding (each test runs both, in one mpiexec).
spam_c_test(test_parallel)
set(GAS10K -spam_scene lattice -spam_lattice_n 100,100 -spam_lattice_jitter 0.3 -spam_h 2 -spam_e0 1 -spam_kinetic_energy 10000)
foreach(n 1 2 4)
  spam_add_test(parallel_periodic36_n${n} ${n} test_parallel ${P36} -steps 100)
  spam_add_test(parallel_gas10k_n${n} ${n} test_parallel ${GAS10K} -steps 100)
endforeach()
# Adaptive steps depend on an error estimate formed by cancellation (5th minus 4th order), which turns
# rounding differences of the sums into step-size differences of order rtol: agreement to rtol, not 1e-10.
spam_add_test(parallel_periodic36_5dp_n2 2 test_parallel ${P36} -ts_rk_type 5dp -ts_adapt_type basic -ts_rtol 1e-8 -ts_atol 1e-8 -steps 100 -tol 1e-8)
spam_add_test(parallel_gas3d_n2 2 test_parallel -spam_dim 3 -spam_lattice_n 12,12,12 -spam_lattice_jitter 0.2 -spam_h 2 -spam_e0 1 -spam_kinetic_energy 1728 -steps 50)
spam_add_test(parallel_md_n2 2 test_parallel ${P36} -spam_model md -spam_potential kernel -steps 100)
spam_add_test(parallel_shocktube_n2 2 test_parallel ${TUBE} -steps 100)

# HDF5 particle output: frames read back through PETSc's HDF5 viewer, no temporary files left.
spam_c_test(test_output)
spam_add_test(output_serial 1 test_output)
spam_add_test(output_mpi2 2 test_output)

# Lattice shear stability (seed section 6.1): hand-checked energy changes, small-strain moduli, phonons.
spam_c_test(test_lattice_stability)
spam_add_test(lattice_stability 1 test_lattice_stability)

# Viscosity, heat conduction and walls (seed section 6.2).
spam_c_test(test_transport_reduction)
spam_add_test(transport_reduction 1 test_transport_reduction ${P36})
spam_add_test(transport_reduction_walls 1 test_transport_reduction -options_file ${SPAM_SCENES}/heatflow.opts -spam_eta 0 -spam_kappa 0 -steps 100)
# Fourier heat flow, Lucy h = 2 (to t = 600, averages after t = 200). The time average's statistical
# error is ~2e-4 (block means); the spread over initial configurations is larger: seeds 1-5 gave 0.103,
# 0.112, 0.105, 0.113, 0.110 (mean 0.109, sd 0.0045). Band: mean - 4 sd = 0.09 up to Fourier's 0.16
# (the seed's 0.128 lies inside); heat in equals heat out within 0.005 (5% of the flux);
# bulk energy balance to 1e-6 of the bulk energy (RK4 accuracy; kinetic energy is quadratic);
# momentum balance with fixed walls to rounding.
set(HEATFLOW -options_file ${SPAM_SCENES}/heatflow.opts)
spam_add_test(heatflow 1 check_figures ${HEATFLOW}
  -check "heat_flux>=0.09,heat_flux<=0.16,heat_flux_err<=0.005,heat_imbalance<=0.005,heat_imbalance>=-0.005,energy_accounting_error_rel<=1e-6,momentum_balance_error<=1e-10")
# the cusp weight function conducts much worse (the seed: 0.06 against 0.128)
spam_add_test(heatflow_cusp 1 check_figures -options_file ${SPAM_SCENES}/heatflow_cusp.opts
  -check "heat_flux>=0.01,heat_flux<=0.08,energy_accounting_error_rel<=1e-6")
# Couette flow, Lucy h = 2, 16,000 RK4 steps: momentum transfer between the seed's 1.17 less 15% and
# Navier-Stokes' 1.6; heat extracted equals the walls' work within 2%; bulk shear stress below 1/15.
spam_add_test(couette 1 check_figures -options_file ${SPAM_SCENES}/couette.opts
  -check "wall_momentum_transfer>=0.995,wall_momentum_transfer<=1.6,heat_extracted_over_work>=0.98,heat_extracted_over_work<=1.02,bulk_sigma_xy>=0.03,bulk_sigma_xy<=0.0667,energy_accounting_error_rel<=1e-6,momentum_balance_error<=1e-10")
# a walled scene in parallel gives the serial answer
spam_add_test(parallel_heatflow_n2 2 test_parallel ${HEATFLOW} -steps 100)
spam_add_test(parallel_couette_n4 4 test_parallel -options_file ${SPAM_SCENES}/couette.opts -steps 100)

# Migration across several subdomains and the periodic boundary at once.
spam_c_test(test_migration)
foreach(n 1 2 4)
  spam_add_test(migration_n${n} ${n} test_migration)
endforeach()
spam_add_test(migration_n3 3 test_migration)

# Integrators (-ts_type leapfrog, stoermer4): orders 2, 4 and RK4's 4 on periodic36 as MD at t = 10, leapfrog's
# energy oscillating without drift where RK4's drifts; on 2 ranks the history of stoermer4 migrates with its
# particles. The smooth quartic potential shows the fourth order cleanly (Lucy's force is C^1 at r = h).
spam_c_test(test_integrators)
set(P36MD ${P36} -spam_model md -spam_potential kernel)
spam_add_test(integrators 1 test_integrators ${P36MD})
spam_add_test(integrators_mpi2 2 test_integrators ${P36MD} -energy_steps 0)
spam_add_test(integrators_quartic 1 test_integrators ${P36} -spam_model md -spam_potential quartic -spam_potential_sigma 1.5 -spam_potential_eps 0.01 -dts 0.05,0.025,0.0125,0.00625 -order_tol 0.15 -energy_steps 0)
# The extrapolated leapfrog (-ts_leapfrog_extrapolate, fix sph's scheme) on the ideal gas, whose pressure depends
# on e, and on a viscous, conducting gas: second order at about one RHS evaluation a step.
spam_add_test(integrators_extrapolated 1 test_integrators ${P36} -extrapolate -energy_steps 0)
spam_add_test(integrators_extrapolated_viscous 1 test_integrators ${P36} -spam_eta 0.2 -spam_kappa 0.2 -extrapolate -energy_steps 0)
# Couette flow with it: the RK4 run's bands (above), at a quarter of the RHS evaluations
spam_add_test(couette_leapfrog 1 check_figures -options_file ${SPAM_SCENES}/couette.opts -ts_type leapfrog -ts_leapfrog_extrapolate
  -check "wall_momentum_transfer>=0.995,wall_momentum_transfer<=1.6,heat_extracted_over_work>=0.98,heat_extracted_over_work<=1.02,bulk_sigma_xy>=0.03,bulk_sigma_xy<=0.0667,momentum_balance_error<=1e-10")
# ... without the option they refuse forces that depend on velocities or e, and adaptive steps
spam_bad(leapfrog_ideal "-spam_eos ideal" -ts_type leapfrog)
spam_bad(stoermer4_ideal "-spam_eos ideal" -ts_type stoermer4)
spam_bad(leapfrog_viscous "-spam_eta" -ts_type leapfrog -spam_eos isentropic -spam_eta 0.1)
spam_bad(stoermer4_adapt "-ts_adapt_type basic" -ts_type stoermer4 -spam_model md -ts_adapt_type basic)

# A term of range 2h (one file, one registration line: tests/c/test_term_wide.c): a vector summed at 2h over a list
# of its own, refreshed on the ghosts, read by a second pair sum at 2h; the energy (c/2) sum |delta|^2 with its force
# conserves E with RK4 (drift measured 1.7e-11 over 200 steps of dt 0.02; a force 10% off drifts 1.5e-3), momentum to rounding; 2 ranks give the serial
# state to rounding
spam_c_test(test_term_wide)
set(WIDE ${P36} -spam_lattice_n 12,12 -spam_kinetic_energy 4 -spam_lattice_jitter 0.2 -spam_widetest_c 0.05 -ts_dt 0.02 -ts_max_steps 200)
spam_add_test(term_wide_n1 1 test_term_wide ${WIDE} -write ${CMAKE_CURRENT_BINARY_DIR}/term_wide.state)
set_tests_properties(term_wide_n1 PROPERTIES FIXTURES_SETUP term_wide)
spam_add_test(term_wide_n2 2 test_term_wide ${WIDE} -compare ${CMAKE_CURRENT_BINARY_DIR}/term_wide.state -rtol 1e-10)
set_tests_properties(term_wide_n2 PROPERTIES FIXTURES_REQUIRED term_wide)

# Smoothed fields on grid nodes (SpamSimGetGridFields: an observer whose destinations are not particles): the density
# and momentum density of a jittered, moving periodic gas on a 96 x 96 grid integrate to the particles' mass and
# momentum to 1e-6 (the midpoint rule's error, measured 1.1e-7 and 2.6e-7, falls ~25 times per halving of the grid
# spacing: 4e-5, 7e-7, 1e-7, 2.5e-9 from 24^2 to 192^2); 2 ranks give the serial grid to rounding; a channel between
# walls (not periodic in y) on 2 ranks too
spam_c_test(test_grid)
set(GRID ${P36} -spam_lattice_n 12,12 -spam_kinetic_energy 20 -spam_lattice_jitter 0.2 -steps 50 -n 96,96)
spam_add_test(grid_fields_n1 1 test_grid ${GRID} -write ${CMAKE_CURRENT_BINARY_DIR}/grid_fields.txt)
set_tests_properties(grid_fields_n1 PROPERTIES FIXTURES_SETUP grid_fields)
spam_add_test(grid_fields_n2 2 test_grid ${GRID} -compare ${CMAKE_CURRENT_BINARY_DIR}/grid_fields.txt)
set_tests_properties(grid_fields_n2 PROPERTIES FIXTURES_REQUIRED grid_fields)
set(GRIDCH -options_file ${SPAM_SCENES}/couette.opts -steps 20 -n 24,20 -periodic_box 0)
spam_add_test(grid_fields_channel_n1 1 test_grid ${GRIDCH} -write ${CMAKE_CURRENT_BINARY_DIR}/grid_channel.txt)
set_tests_properties(grid_fields_channel_n1 PROPERTIES FIXTURES_SETUP grid_channel)
spam_add_test(grid_fields_channel_n2 2 test_grid ${GRIDCH} -compare ${CMAKE_CURRENT_BINARY_DIR}/grid_channel.txt)
set_tests_properties(grid_fields_channel_n2 PROPERTIES FIXTURES_REQUIRED grid_channel)

# Behaviour kept across refactorings: 100-step states recorded on an earlier commit (tests/c/regression/,
# record.sh regenerates them), matched to 1e-13 relative on 1 rank and to rounding on 2 and 4.
spam_c_test(test_regression)
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/regression/cases.txt SPAM_REGRESSION_CASES REGEX "^[^#]")
foreach(line ${SPAM_REGRESSION_CASES})
  separate_arguments(words UNIX_COMMAND "${line}")
  list(POP_FRONT words name ranks)
  string(REPLACE "," ";" ranks "${ranks}")
  foreach(n ${ranks})
    if(n EQUAL 1)
      set(tol 1e-13)
    else()
      set(tol 1e-10)
    endif()
    spam_add_test(regression_${name}_n${n} ${n} test_regression ${words} -steps 100 -rtol ${tol} -compare ${CMAKE_CURRENT_SOURCE_DIR}/regression/${name}.state)
  endforeach()
endforeach()

# The layer order: pure pair functions include only petscsys.h, MPI outside parallel/ only for reductions,
# no private header includes a layer above it, spam's TS types never read SpamSim.
add_test(NAME layering COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.py ${CMAKE_SOURCE_DIR}/libspam)
# How tangled the data is (SpamSim's fields, the files that see them, writes from outside a field's module,
# places that branch on a pair kind, hand-written pair loops): each count at most its recorded bound, which is
# lowered when a count falls (share/tools/structure_counts.json); the counter's own parsing on a synthetic tree.
add_test(NAME structure_counts COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/share/tools/structure_counts.py --check ${CMAKE_SOURCE_DIR}/share/tools/structure_counts.json)
add_test(NAME structure_counts_selftest COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/share/tools/structure_counts.py --selftest)
# Pair rules as data: with every pair given the md kind (-spam_rule_rates *:*=md), the smoothed particles of
# periodic36 move exactly as MD atoms (-spam_model md, the recorded md_leapfrog state), bit for bit; the leapfrog
# accepts the ideal gas then, since no pair uses its pressure. Their energies are booked differently (the
# particles keep their e), so the total energy is not compared.
spam_add_test(rules_md_is_md 1 test_regression ${P36} -spam_rule_rates *:*=md -spam_potential kernel -ts_type leapfrog -steps 100 -rtol 0 -skip_energy
  -compare ${CMAKE_CURRENT_SOURCE_DIR}/regression/md_leapfrog.state)
spam_add_test(rules_md_is_md_n2 2 test_regression ${P36} -spam_rule_rates fluid:fluid=md -spam_potential kernel -ts_type leapfrog -steps 100 -rtol 1e-10 -skip_energy
  -compare ${CMAKE_CURRENT_SOURCE_DIR}/regression/md_leapfrog.state)
spam_bad(rule_type "unknown particle type 'gas'" -spam_rule_rates fluid:gas=md)
spam_bad(rule_kind "the density pass takes the pair kinds none, density, not md" -spam_rule_density fluid:fluid=md)
spam_bad(rule_syntax "is not TYPE:TYPE=KIND" -spam_rule_gradients fluid=none)

# Equations of state on their own: the seed's dense fluid (section 8; its expansion point, exact derivatives,
# range, and the wall energy: the exact inverse by default, the seed's third fit reading back ~10.45 at T = 10)
# and the Tait liquid.
spam_c_test(test_eos)
spam_add_test(eos 1 test_eos)
# The dense fluid in a run: periodic36 at its expansion point (E/N = 1.443), viscous and conducting, RK4 dt = 0.01
# (a fifth of the sound estimate): E conserved to RK4 accuracy, no instability.
spam_add_test(dense_periodic36 1 check_figures ${P36} -spam_eos dense -spam_e0 1.443 -spam_kinetic_energy 3 -spam_eta 0.1 -spam_kappa 0.1 -ts_dt 0.01 -ts_max_steps 2000
  -check "energy_drift_rel<=1e-6,energy_drift_rel>=-1e-6,unstable<=0")
# A standing sound wave in the Tait liquid (share/scenes/tait_wave.opts): omega/k within 2% of sqrt(dP/drho).
spam_c_test(test_sound_wave)
spam_add_test(sound_wave_tait 1 test_sound_wave -options_file ${SPAM_SCENES}/tait_wave.opts)
spam_add_test(sound_wave_tait_mpi2 2 test_sound_wave -options_file ${SPAM_SCENES}/tait_wave.opts)
spam_bad(tait_c0 "-spam_eos_tait_c0" -spam_eos tait -spam_eos_tait_c0 0)
spam_bad(tait_gamma "-spam_eos_tait_gamma" -spam_eos tait -spam_eos_tait_gamma -1)
spam_bad(dense_p "-spam_eos_dense_p takes 5" -spam_eos dense -spam_eos_dense_p 5,8)
spam_bad(dense_wall "-spam_eos_dense_wall_energy" -spam_eos dense -spam_eos_dense_wall_energy foo)
spam_bad(lattice_wave_mode "-spam_lattice_wave_mode" -spam_lattice_wave 0.1 -spam_lattice_wave_mode 0)
# A state the EOS cannot hold (the dense fluid at e = 0: kT < 0) stops the run as unstable, reason 5, not used
spam_add_test(dense_out_of_range 1 check_figures ${P36} -spam_eos dense -spam_e0 0 -ts_max_steps 100 -check "unstable>=1,unstable_reason>=5,unstable_reason<=5,unstable_step<=1")

# Types written outside the library with the public header only (a kernel, an EOS, a potential), each a copy of a
# built-in one: bit for bit the recorded built-in state; after SpamFinalizePackage() the built-ins come back and
# the user's types must be registered again.
spam_c_test(test_register)
set(REGDIR ${CMAKE_CURRENT_SOURCE_DIR}/regression)
spam_add_test(register_eos 1 test_register ${P36} -spam_eos userideal -compare ${REGDIR}/periodic36.state)
spam_add_test(register_kernel 1 test_register ${P36} -spam_kernel userlucy -compare ${REGDIR}/periodic36.state)
spam_add_test(register_potential 1 test_register ${P36} -spam_model md -spam_potential userquartic -spam_potential_sigma 1.5 -spam_potential_eps 0.01 -ts_type stoermer4 -compare ${REGDIR}/md_stoermer4.state)
spam_add_test(register_after_finalize 1 test_register ${P36} -finalize_first -compare ${REGDIR}/periodic36.state)
# The messages that list the registered types are made from the registries: with the user's types registered
# (test_register: userlucy, userbroken, userideal, userquartic), an unknown name is answered with them too; the
# lists of the types with a capability (a second derivative, a linearisation, a pressure that depends on e) are
# made by asking each registered type, so the user's copies are left out where they lack it (userlucy has no w'')
# and listed where they have it (userideal's P depends on e); a type that cannot be made (userbroken) is left out
# and its error does not replace the message's.
function(spam_bad_register name pattern)
  add_test(NAME bad_register_${name} COMMAND ${BAD} "${pattern}" -- $<TARGET_FILE:test_register> ${ARGN} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
endfunction()
spam_bad_register(kernel "Unknown weight function -spam_kernel foo: use lucy, cusp, monaghan, userlucy or userbroken" ${P36} -spam_kernel foo)
spam_bad_register(eos "Unknown equation of state -spam_eos foo: use ideal, isentropic, rho2m1, dense, tait, gamma or userideal" ${P36} -spam_eos foo)
spam_bad_register(potential "Unknown pair potential -spam_potential foo: use kernel, quartic or userquartic" ${P36} -spam_model md -spam_potential foo)
spam_bad_register(pair_potential "Unknown pair potential -spam_potential_atom:argon lj: use kernel, quartic or userquartic" ${P36} -spam_types fluid,atom,wall,argon -spam_type_argon_class atom -spam_potential_atom:argon lj)
spam_bad_register(jvp_kernel "-spam_kernel userlucy provides no second derivative (the weight functions with one: lucy, cusp and monaghan)" ${P36} -spam_kernel userlucy -spam_lyapunov 1)
spam_bad_register(jvp_eos "-spam_eos userideal provides no linearisation (d(P/rho^2)/drho and d(P/rho^2)/de; the equations of state with one: ideal, isentropic and rho2m1)" ${P36} -spam_eos userideal -spam_lyapunov 1)
spam_bad_register(jvp_kernel_potential "-spam_potential kernel with -spam_kernel userlucy, which provides no second derivative (the weight functions with one: lucy, cusp and monaghan)" ${P36} -spam_model md -spam_potential kernel -spam_kernel userlucy -spam_lyapunov 1)
spam_bad_register(jvp_potential "the potential userquartic of the pair atom:atom provides no second derivative (the pair potentials with one: kernel and quartic)" ${P36} -spam_model md -spam_potential userquartic -spam_potential_sigma 1.5 -spam_potential_eps 0.01 -spam_lyapunov 1)
spam_bad_register(tube_eos "the pressure of -spam_eos isentropic does not depend on e: use -spam_eos ideal, dense, gamma or userideal (the equations of state whose pressure does)" -options_file ${SPAM_SCENES}/shocktube.opts -spam_eos isentropic)

# Global state slots: 7 of them (two records) integrated by RK4 beside periodic36's particles, which do not notice;
# on 1, 2 and 4 ranks; the position-force integrators refuse them by name.
spam_c_test(test_global)
foreach(n 1 2 4)
  spam_add_test(global_slots_n${n} ${n} test_global ${P36} -ts_max_steps 100 -compare ${REGDIR}/periodic36.state)
endforeach()
add_test(NAME bad_global_slots_leapfrog COMMAND ${BAD} "integrates particles' slots only" -- $<TARGET_FILE:test_global> ${P36} -spam_eos isentropic -ts_type leapfrog -ts_max_steps 10 -compare ${REGDIR}/periodic36.state WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})

# Time-series statistics on synthetic series (AR(1), white noise, a start-up transient, 10^7 samples, ratios):
# tau within 20%, one-sigma coverage in [55%, 80%] over 200 runs, MSER's start after the transient, bounded bytes.
spam_c_test(test_stats)
spam_add_test(stats 1 test_stats)
# The wall figures through the statistics module: the averaging start chosen by MSER after the jittered start's
# transient (later than -spam_average_after 200), errors from the measured autocorrelation times, heat/work with
# the error of a ratio of correlated means
spam_add_test(couette_statistics 1 check_figures -options_file ${SPAM_SCENES}/couette.opts -ts_type leapfrog -ts_leapfrog_extrapolate
  -check "average_from_time>=200,wall_momentum_transfer_tau>=0.01,wall_momentum_transfer_err>=1e-5,wall_momentum_transfer_err<=0.02,heat_extracted_over_work_err>=1e-5,heat_extracted_over_work_err<=0.02")
# A wall scene stopped before -spam_average_after still gives its figures (every interval averaged, the rule says so)
spam_add_test(couette_short 1 check_figures -options_file ${SPAM_SCENES}/couette.opts -ts_max_steps 400 -check "wall_momentum_transfer>=0.5,average_err_lower_bound>=1")

# Issue 14, masses by type (doc/equations.md). With every mass equal but the per-member loops forced
# (-spam_mass_typed_always, masses given per type), the recorded single-mass states bit for bit: Euler, viscous and
# conducting, walls and gravity, MD.
set(P36H ${P36} -spam_lattice_n 12,12 -spam_lattice_atom_strip 4,8 -spam_potential kernel -spam_kinetic_energy 4 -spam_e0 0.1)
spam_add_test(mass_typed_equal_periodic36 1 test_regression ${P36} -spam_mass_typed_always -spam_mass_fluid 1 -spam_mass_atom 1 -steps 100 -rtol 0 -compare ${REGDIR}/periodic36.state)
spam_add_test(mass_typed_equal_viscous 1 test_regression ${P36} -spam_eta 0.2 -spam_eta_v 0.1 -spam_kappa 0.2 -spam_rho_mean arithmetic -spam_mass_typed_always -spam_mass_atom 1 -steps 100 -rtol 0 -compare ${REGDIR}/viscous_periodic.state)
spam_add_test(mass_typed_equal_walls 1 test_regression -options_file ${SPAM_SCENES}/heatflow.opts -spam_channel_start rest -spam_gravity 0,-0.05 -spam_mass_typed_always -spam_mass_wall 1 -steps 100 -rtol 0 -compare ${REGDIR}/heatflow_gravity.state)
spam_add_test(mass_typed_equal_md 1 test_regression ${P36} -spam_model md -spam_potential kernel -ts_type leapfrog -spam_mass_typed_always -spam_mass_atom 1 -steps 100 -rtol 0 -compare ${REGDIR}/md_leapfrog.state)
# Two types of masses 1 and 2 (a strip of atoms of mass 2 in a 12x12 ideal gas; then the fluid of mass 2, viscous
# and conducting): momentum to 1e-12, energy to RK4 accuracy at dt = 0.025 (3.7e-8 and 5.8e-9 measured; 3.1e-9 at
# dt = 0.0125: it converges with the step, as a wrong mass would not).
spam_add_test(mass_two_types 1 check_figures ${P36H} -spam_mass_atom 2 -ts_dt 0.025 -ts_max_steps 2000 -check "momentum_max<=1e-12,energy_drift_rel<=1e-7,energy_drift_rel>=-1e-7")
spam_add_test(mass_two_types_viscous 1 check_figures ${P36H} -spam_mass_fluid 2 -spam_eta 0.1 -spam_kappa 0.1 -ts_dt 0.025 -ts_max_steps 2000 -check "momentum_max<=1e-12,energy_drift_rel<=1e-7,energy_drift_rel>=-1e-7")
spam_add_test(mass_two_types_n2 2 check_figures ${P36H} -spam_mass_atom 2 -ts_dt 0.025 -ts_max_steps 2000 -check "momentum_max<=1e-12,energy_drift_rel<=1e-7,energy_drift_rel>=-1e-7")
spam_bad(mass_atom "-spam_mass_atom must be positive" -spam_mass_atom -1)

# Thermostats (terms/thermostat.c) on the dense MD fluid (share/scenes/dense_md.opts: 256 atoms, quartic phi, rho = 1,
# kT = 1, RK4 dt = 0.002), 2000 steps from the melting lattice. Isokinetic: K constant to RK4 accuracy (7.8e-8
# measured), E + R conserved (2.6e-7). Nose-Hoover: E + K0 tau^2 zeta^2 + ... = E + R conserved (2.5e-7 measured);
# over 20000 steps (t = 40, tau = 0.2) the mean kinetic temperature 0.9997 +- 0.0034: the band 1 +- 0.02.
set(DENSE -options_file ${SPAM_SCENES}/dense_md.opts)
spam_add_test(thermostat_isokinetic 1 check_figures ${DENSE} -spam_thermostat_until 1e9 -spam_average_after 1 -ts_max_steps 2000 -check "atom_kinetic_drift_rel<=1e-6,thermostat_conserved_drift_rel<=1e-6")
spam_add_test(thermostat_nosehoover 1 check_figures ${DENSE} -spam_thermostat nosehoover -spam_thermostat_until 1e9 -spam_average_after 1 -ts_max_steps 2000 -check "thermostat_conserved_drift_rel<=1e-6,momentum_max<=1e-11")
spam_add_test(thermostat_nosehoover_kT 1 check_figures ${DENSE} -spam_thermostat nosehoover -spam_thermostat_until 1e9 -spam_average_after 4 -ts_max_steps 20000 -check "atom_kT>=0.98,atom_kT<=1.02,thermostat_conserved_drift_rel<=1e-5")
spam_add_test(thermostat_nosehoover_n2 2 check_figures ${DENSE} -spam_thermostat nosehoover -spam_thermostat_until 1e9 -spam_average_after 1 -ts_max_steps 2000 -check "thermostat_conserved_drift_rel<=1e-6")
# by type and region: the atoms of the lower half of a hybrid strip (fluid untouched), E + R to RK4 accuracy
spam_add_test(thermostat_region 1 check_figures ${P36H} -spam_thermostat nosehoover -spam_thermostat_T 0.02 -spam_thermostat_types atom -spam_thermostat_region 0,6 -ts_dt 0.025 -ts_max_steps 2000 -check "thermostat_conserved_drift_rel<=1e-7")
# A step redone after a stale neighbour list (-spam_skin 0.05 makes one in these 2000 steps) restores the
# thermostat's zeta and reservoir with the particles: E + R to 2.5e-7 (1.4e-3 when they kept the rejected step's).
spam_add_test(thermostat_redo 1 check_figures ${DENSE} -spam_thermostat nosehoover -spam_thermostat_until 1e9 -spam_average_after 1 -ts_max_steps 2000 -spam_skin 0.05 -check "thermostat_conserved_drift_rel<=1e-6")
# The all-MD channels (share/scenes/md_couette.opts, md_heatflow.opts): the atom:wall quartic holds every atom, two
# Nose-Hoover baths in slabs at the walls (kT 1.05 and 0.95, fading in over one unit, velocities relative to each
# slab's mean) take the heat; over t = 15 the bulk's energy with the reservoir balances the walls' work to 1e-5
# (3e-7 measured) and the momentum balance holds to rounding (the baths move no momentum; with
# -spam_thermostat_frame lab the friction drags the sheared slabs: 3.5). 2 ranks give the serial state to rounding.
set(MDHEAT -options_file ${SPAM_SCENES}/md_heatflow.opts -spam_average_after 5)
set(MDCOU -options_file ${SPAM_SCENES}/md_couette.opts -spam_average_after 5)
spam_add_test(md_channel_heatflow 1 check_figures ${MDHEAT} -ts_max_steps 2000 -check "unstable<=0,energy_accounting_error_rel<=1e-5,momentum_balance_error<=1e-9,thermostat_conserved_drift_rel<=1e-5")
spam_add_test(md_channel_couette 1 check_figures ${MDCOU} -ts_max_steps 2000 -check "unstable<=0,energy_accounting_error_rel<=1e-5,momentum_balance_error<=1e-9,wall_momentum_transfer>=0")
spam_add_test(md_channel_state 1 test_regression ${MDCOU} -steps 300 -write ${CMAKE_CURRENT_BINARY_DIR}/md_channel.state)
set_tests_properties(md_channel_state PROPERTIES FIXTURES_SETUP md_channel)
spam_add_test(md_channel_n2 2 test_regression ${MDCOU} -steps 300 -rtol 1e-10 -compare ${CMAKE_CURRENT_BINARY_DIR}/md_channel.state)
set_tests_properties(md_channel_n2 PROPERTIES FIXTURES_REQUIRED md_channel)
# The Irving-Kirkwood heat flux's convective phi_i, from the fluxes' own pair visit, against the potential energy's
# sweep, particle by particle at every sample: the atom:wall pairs have a quartic of their own (the visit once took
# -spam_potential for every pair: 6.9 off at a scale of 8.4), on 1 and 2 ranks
foreach(n 1 2)
  spam_add_test(ik_phi_own_potential_n${n} ${n} check_figures ${MDHEAT} -ts_max_steps 200 -spam_flux_check -check "ik_phi_check_err<=1e-12,ik_phi_check_scale>=1")
endforeach()
spam_bad(thermostat_region_pairs "-spam_thermostat_region takes pairs y0,y1[,y2,y3,...]" -spam_thermostat isokinetic -spam_thermostat_region 0,1,2)
spam_bad(thermostat_region_overlap "-spam_thermostat_region: regions 0 and 1 overlap" -spam_thermostat isokinetic -spam_thermostat_region 0,2,1,3)
spam_bad(thermostat_T_count "-spam_thermostat_T takes one kT or one per region of -spam_thermostat_region (2), got 3" -spam_thermostat nosehoover -spam_thermostat_region 0,1,2,3 -spam_thermostat_T 1,1,1)
spam_bad(thermostat_ramp "-spam_thermostat_ramp 1. is wider than half the slab 0.,1." -spam_thermostat isokinetic -spam_thermostat_region 0,1 -spam_thermostat_ramp 1)
spam_bad(thermostat_frame "-spam_thermostat_frame" -spam_thermostat isokinetic -spam_thermostat_frame wall)
spam_bad(thermostat_kind "-spam_thermostat" -spam_thermostat berendsen)
spam_bad(thermostat_types "-spam_thermostat_types: unknown particle type 'gas' (the types of -spam_types are fluid, atom, wall)" -spam_thermostat isokinetic -spam_thermostat_types atom,gas)
spam_bad(thermostat_tau "-spam_thermostat_tau must be positive" -spam_thermostat nosehoover -spam_thermostat_tau 0)
# The dense fluid's MD pressure (virial) and energy per particle after t = 10 of isokinetic equilibration and 10 of
# NVE: 5.18 and 1.506 at the kT = 1.045 the switch-off left (the seed's expansions give 5.16 and 1.51 there).
spam_add_test(dense_md_short 1 check_figures ${DENSE} -ts_max_steps 10000 -check "pv_over_n_eps>=4.9,pv_over_n_eps<=5.4,e_over_n_eps>=1.4,e_over_n_eps<=1.6,energy_drift_rel<=1e-5,momentum_max<=1e-11")

# The hybrid (share/scenes/hybrid_periodic.opts, seed section 10): a strip of atoms inside a viscous conducting ideal
# gas, one mass, phi = w. The full 10^4 steps give energy_drift_rel 5.7e-9, momentum 2e-14 and
# atom_kinetic_decay_rate 0.018; here 2000 steps (2.9e-9 measured).
set(HYB -options_file ${SPAM_SCENES}/hybrid_periodic.opts)
spam_add_test(hybrid_periodic 1 check_figures ${HYB} -ts_max_steps 2000 -check "energy_drift_rel<=1e-8,momentum_max<=1e-12,atom_kinetic_decay_rate>=0.005")
spam_add_test(hybrid_periodic_n2 2 check_figures ${HYB} -ts_max_steps 1000 -check "energy_drift_rel<=1e-8,momentum_max<=1e-12")
# Its limits, bit for bit over 100 steps: every site an atom is the pure MD run of the same lattice (-spam_model md);
# no site an atom is the pure SPAM run.
set(HYBPURE -options_file ${SPAM_SCENES}/periodic36.opts -spam_lattice_n 16,16 -spam_kinetic_energy 8 -spam_e0 0.1 -spam_eta 0.1 -spam_kappa 0.1 -spam_potential kernel -ts_dt 0.02)
add_test(NAME hybrid_limit_md COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/same_state.sh $<TARGET_FILE:test_regression> ${CMAKE_CURRENT_BINARY_DIR}/hybrid_limit_md.state 100 -- ${HYBPURE} -spam_model md -- ${HYB} -spam_lattice_atom_strip -1,100 WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
add_test(NAME hybrid_limit_spam COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/same_state.sh $<TARGET_FILE:test_regression> ${CMAKE_CURRENT_BINARY_DIR}/hybrid_limit_spam.state 100 -- ${HYBPURE} -- ${HYB} -spam_lattice_atom_strip 100,101 WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(hybrid_limit_md hybrid_limit_spam PROPERTIES ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
spam_bad(lattice_strip "-spam_lattice_atom_strip takes y0,y1 with y0 < y1" -spam_lattice_atom_strip 3,1)
# Section 10's private temperatures and the subsystem pressures (monitor/private.c), averaged from t = 10 over 2000
# steps: the atoms' mean private kT (about the local smoothed velocity) against their kinetic kT, 0.0132 +- 0.0019
# against 0.0136 +- 0.0024 (ratio 0.97 measured); the atoms' virial pressure against the continuum's, 0.199 +- 0.030
# against 0.208 +- 0.009 (ratio 0.96). Bands: the ratios within 1 +- 0.25 and 1 +- 0.3 (about two errors). On 2 ranks
# the same figures to 1e-9 (1e-14 measured). tests/python/test_private.py checks the definition itself.
spam_add_test(hybrid_private 1 check_figures ${HYB} -ts_max_steps 2000 -check "atom_private_over_kinetic_kT>=0.75,atom_private_over_kinetic_kT<=1.25,pressure_atoms_over_fluid>=0.7,pressure_atoms_over_fluid<=1.3")
add_test(NAME hybrid_private_n2 COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/same_figures_ranks.py $<TARGET_FILE:spam_driver> ${MPIEXEC_EXECUTABLE} 2 1e-9 ${CMAKE_CURRENT_BINARY_DIR} hybrid_private
  atom_private_kT,atom_kinetic_kT,fluid_private_kT,pressure_atoms,pressure_fluid -- ${HYB} -ts_max_steps 1000 WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(hybrid_private_n2 PROPERTIES PROCESSORS 2 PASS_REGULAR_EXPRESSION "OK")
spam_bad(private_every "-spam_private_every takes a step count >= 1 and -spam_private_bins a bin count >= 0, got 0 and 0" -spam_private_every 0)
# Particle types as data (model/types.c): a binary MD mixture of the built-in atoms and a user-named species,
# share/scenes/binary_md.opts (masses 1 and 2, sigma 1, 1.1 across, 1.2). 2000 RK4 steps of dt = 0.001 conserve
# E to 2.0e-9 (measured) and the momentum to 4e-14; swapping the species' labels (the heavy, large ones named atom,
# the others a user-named xenon: every number the same) gives the same state bit for bit; 2 ranks the serial state
# to rounding.
set(BINMD -options_file ${SPAM_SCENES}/binary_md.opts)
set(BINMD_SWAP -options_file ${CMAKE_CURRENT_SOURCE_DIR}/options/binary_md_swapped.opts)
spam_add_test(types_binary_md 1 check_figures ${BINMD} -check "energy_drift_rel<=1e-8,momentum_max<=1e-12")
add_test(NAME types_binary_md_swap COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/same_state.sh $<TARGET_FILE:test_regression> ${CMAKE_CURRENT_BINARY_DIR}/types_binary_md.state 200 -- ${BINMD} -- ${BINMD_SWAP} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(types_binary_md_swap PROPERTIES ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1" FIXTURES_SETUP types_binary)
spam_add_test(types_binary_md_n2 2 test_regression ${BINMD} -steps 200 -rtol 1e-10 -compare ${CMAKE_CURRENT_BINARY_DIR}/types_binary_md.state)
set_tests_properties(types_binary_md_n2 PROPERTIES FIXTURES_REQUIRED types_binary)
# the particles scene: the first frame as extended XYZ, read back by its type column and by the species names alone
add_test(NAME types_particles_file COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/types_particles_file.sh $<TARGET_FILE:spam_driver> $<TARGET_FILE:test_regression> ${CMAKE_CURRENT_BINARY_DIR} ${SPAM_SCENES}/binary_md.opts WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(types_particles_file PROPERTIES ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
# the default list is the built-in three: naming it changes nothing (bit for bit against the pinned MD state)
spam_add_test(types_default_list 1 test_regression ${P36} -spam_model md -spam_potential kernel -ts_type leapfrog -spam_types fluid,atom,wall -steps 100 -rtol 0 -compare ${REGDIR}/md_leapfrog.state)
# a user-named type of class atom, with the atoms' mass and potential, is the atom: the pure MD run bit for bit
spam_add_test(types_alias_atom 1 test_regression ${P36} -spam_model md -spam_potential kernel -ts_type leapfrog -spam_types fluid,atom,wall,ar -spam_type_ar_class atom -spam_lattice_type ar -steps 100 -rtol 0 -compare ${REGDIR}/md_leapfrog.state)
# bad types: the option and the allowed values named
spam_bad(types_class_missing "-spam_type_argon_class: the type argon of -spam_types needs its behaviour class, fluid, atom or wall" -spam_types fluid,atom,wall,argon)
spam_bad(types_class_unknown "-spam_type_argon_class: unknown class 'gas' (the classes are fluid, atom or wall)" -spam_types fluid,atom,wall,argon -spam_type_argon_class gas)
spam_bad(types_builtin_first "-spam_types atom,fluid: the list starts with the built-in types fluid,atom,wall" -spam_types atom,fluid)
spam_bad(types_name_chars "the type name 'ar_1' has a '_'" -spam_types fluid,atom,wall,ar_1)
spam_bad(types_name_twice "the type argon is named twice" -spam_types fluid,atom,wall,argon,argon)
spam_bad(types_builtin_class "-spam_type_atom_class: the built-in type atom is its own class" -spam_type_atom_class fluid)
spam_bad(types_class_unknown_type "-spam_type_xenon_class: unknown particle type 'xenon' (the types of -spam_types are fluid, atom, wall)" -spam_type_xenon_class atom)
spam_bad(types_pair_unknown "-spam_potential_atom:xenon_sigma: unknown particle type 'xenon' (the types of -spam_types are fluid, atom, wall, argon)" -spam_types fluid,atom,wall,argon -spam_type_argon_class atom -spam_potential_atom:xenon_sigma 2)
spam_bad(types_pair_potential "Unknown pair potential -spam_potential_atom:argon lj: use kernel or quartic" -spam_types fluid,atom,wall,argon -spam_type_argon_class atom -spam_potential_atom:argon lj)
spam_bad(types_pair_twice "-spam_potential_atom:argon and -spam_potential_argon:atom name one pair" -spam_types fluid,atom,wall,argon -spam_type_argon_class atom -spam_potential_atom:argon quartic -spam_potential_argon:atom quartic)
spam_bad(types_strip "-spam_lattice_strip_type: unknown particle type 'xenon' (the types of -spam_types are fluid, atom, wall)" -spam_lattice_atom_strip 1,2 -spam_lattice_strip_type xenon)
spam_bad(types_rule "-spam_rule_rates: unknown particle type 'xenon' (the types of -spam_types are fluid, atom, wall, argon)" -spam_types fluid,atom,wall,argon -spam_type_argon_class atom -spam_rule_rates atom:xenon=md)
# Checkpoint and restart (io/checkpoint.c): a run of N steps against a run of N/2 steps that writes a checkpoint,
# restarted from it for the rest; the final states (every slot of every record, by id) and with --figures the
# summaries' figures and series agree bit for bit on the ranks that wrote the checkpoint, to rounding on another
# number of ranks; a run killed (SIGKILL) at a random moment after its first checkpoint restarts and reaches the
# uninterrupted run's state and summary.
set(CKPT ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/checkpoint_restart.py --driver $<TARGET_FILE:spam_driver> --mpiexec ${MPIEXEC_EXECUTABLE} --workdir ${CMAKE_CURRENT_BINARY_DIR})
function(spam_ckpt name ranks)
  add_test(NAME checkpoint_${name} COMMAND ${CKPT} --name ckpt_${name} ${ARGN} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(checkpoint_${name} PROPERTIES ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1" PROCESSORS ${ranks} PASS_REGULAR_EXPRESSION "OK")
endfunction()
spam_ckpt(p36 1 --steps 400 --figures -- ${P36})
spam_ckpt(couette 1 --steps 40 --figures -- -options_file ${SPAM_SCENES}/couette.opts)              # wall ledgers
spam_ckpt(couette_profiles 1 --steps 400 --figures -- -options_file ${SPAM_SCENES}/couette.opts -spam_average_after 5)  # wall rates, profiles
spam_ckpt(lyapunov 1 --steps 600 --figures -- -options_file ${SPAM_SCENES}/lyapunov16.opts)       # tangent vectors, the sums past the transient
# the trace sweep's running integral (viscous, conducting, walls) through a restart, on 1 and 2 ranks
spam_ckpt(lyapunov_couette 1 --steps 40 --figures -- -options_file ${SPAM_SCENES}/couette.opts -spam_lyapunov 2 -spam_lyapunov_transient 0)
spam_ckpt(lyapunov_couette_mpi2 2 --ranks 2 --steps 40 --figures -- -options_file ${SPAM_SCENES}/couette.opts -spam_lyapunov 2 -spam_lyapunov_transient 0)
spam_ckpt(stoermer4 1 --steps 40 --figures -- ${P36} -spam_model md -ts_type stoermer4)           # history slots, the scheme's counters
spam_ckpt(leapfrog 1 --steps 40 --figures -- ${P36} -spam_model md -ts_type leapfrog)
spam_ckpt(adaptive 1 --steps 40 --figures -- ${P36} -ts_rk_type 5dp -ts_adapt_type basic)         # the step size
spam_ckpt(couette_mpi2 2 --ranks 2 --steps 400 --tol 1e-10 --figures -- -options_file ${SPAM_SCENES}/couette.opts -spam_average_after 5)
spam_ckpt(couette_mpi2_bits 2 --ranks 2 --steps 40 -- -options_file ${SPAM_SCENES}/couette.opts)  # the state bit for bit on 2 ranks too
spam_ckpt(couette_2to1 2 --ranks 2 --restart-ranks 1 --tol 1e-10 --figures --steps 40 -- -options_file ${SPAM_SCENES}/couette.opts)
spam_ckpt(couette_1to3 3 --ranks 1 --restart-ranks 3 --tol 1e-10 --figures --steps 40 -- -options_file ${SPAM_SCENES}/couette.opts)
spam_ckpt(hybrid_fluxes 1 --steps 400 --figures -- -options_file ${SPAM_SCENES}/hybrid_couette.opts -spam_average_after 2 -spam_flux_every 5)  # IK statistics, slab profiles, atoms
spam_ckpt(hybrid_fluxes_mpi2 2 --ranks 2 --steps 200 --tol 1e-10 --figures -- -options_file ${SPAM_SCENES}/hybrid_couette.opts -spam_average_after 2 -spam_flux_every 5)
spam_ckpt(kill 1 --kill --every 200 --steps 6000 --figures -- -options_file ${SPAM_SCENES}/couette.opts)

# A restart from what is not a checkpoint of this run: an error naming the file and what is wrong.
add_test(NAME checkpoint_bad_files COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/checkpoint_bad_files.py $<TARGET_FILE:spam_driver> ${SPAM_SCENES} ${CMAKE_CURRENT_BINARY_DIR} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(checkpoint_bad_files PROPERTIES FIXTURES_SETUP ckpt_files)
function(spam_bad_restart name pattern file)
  spam_bad(restart_${name} "${pattern}" -spam_restart ${CMAKE_CURRENT_BINARY_DIR}/${file} ${ARGN})
  set_tests_properties(bad_restart_${name} PROPERTIES FIXTURES_REQUIRED ckpt_files)
endfunction()
spam_bad_restart(truncated "ckpt_truncated.h5 is not a whole HDF5 file (truncated" ckpt_truncated.h5)
spam_bad_restart(foreign "ckpt_foreign.h5 is not a spam checkpoint: it has no root attribute format" ckpt_foreign.h5)
spam_bad_restart(output "ckpt_output.h5 is spam's particle output (format spam-particles), not a checkpoint" ckpt_output.h5)
# options the restart takes from the checkpoint must agree where given (the P36 options of spam_bad restate a periodic lattice)
spam_bad_restart(scene "ckpt_couette.h5 was written with -spam_scene channel, this run has -spam_scene lattice" ckpt_couette.h5 -spam_scene lattice)
spam_bad_restart(dim "ckpt_dim1.h5 was written with -spam_dim 1, this run has -spam_dim 2" ckpt_dim1.h5 -spam_dim 2)
spam_bad_restart(missing "ckpt_none.h5: cannot read the checkpoint: No such file" ckpt_none.h5)
spam_bad_restart(h "was written with -spam_h 1.5, this run has -spam_h 2" ckpt_p36.h5 -spam_h 2)
spam_bad_restart(slots "ckpt_p36.h5 was written by a run that did not set -spam_lyapunov (it ran with the default), this run has -spam_lyapunov 2" ckpt_p36.h5 -spam_lyapunov 2)
spam_bad_restart(integrator "was written with -ts_rk_type 4, this run has -ts_rk_type 5dp" ckpt_p36.h5 -ts_rk_type 5dp)
spam_bad_restart(count "was written with -spam_lattice_n 6,6, this run has -spam_lattice_n 6,7" ckpt_p36.h5 -spam_lattice_n 6,7)
spam_bad_restart(eos "was written with -spam_eos ideal, this run has -spam_eos tait" ckpt_p36.h5 -spam_eos tait)
spam_bad_restart(types "did not set -spam_types (it ran with the default), this run has -spam_types fluid,atom,wall,argon" ckpt_p36.h5 -spam_types fluid,atom,wall,argon -spam_type_argon_class atom)
spam_bad_restart(twin "-spam_checkpoint and -spam_restart do not carry the twin" ckpt_p36.h5 -spam_twin chaos)
# a checkpoint of a format this build does not read (ckpt_future.h5: format_version 2, its /state gone): refused
# by name with its version, before anything else of it is read
spam_bad_restart(future_version "-spam_restart ${CMAKE_CURRENT_BINARY_DIR}/ckpt_future.h5: checkpoint format_version 2, this spam reads version 1" ckpt_future.h5)
# Checkpoints users already have keep loading (tests/c/regression/legacy/README.md): couette_f8e020c.h5, written
# by commit f8e020c (before the SpamModel/SpamStage refactoring) on 1 rank, format_version 1, step 300 of couette;
# restarted for 100 steps, the state (x, v, e by id, total energy) is the one f8e020c's own restart computed
# (couette_f8e020c_restart100.state, equal to its uninterrupted 400-step run): bit for bit on 1 rank, to rounding
# on 2 (a restart on another number of ranks, README's checkpoint section). Do not regenerate these files.
set(LEGACY ${REGDIR}/legacy)
foreach(n 1 2)
  if(n EQUAL 1)
    set(tol 0)
  else()
    set(tol 1e-10)
  endif()
  spam_add_test(legacy_checkpoint_couette_f8e020c_n${n} ${n} test_regression -options_file ${SPAM_SCENES}/couette.opts
    -spam_restart ${LEGACY}/couette_f8e020c.h5 -steps 100 -rtol ${tol} -compare ${LEGACY}/couette_f8e020c_restart100.state)
endforeach()
spam_bad(checkpoint_every "-spam_checkpoint_every 5 needs the file to write: -spam_checkpoint FILE.h5" -spam_checkpoint_every 5)
spam_bad(checkpoint_dir "Cannot write the checkpoint -spam_checkpoint /nonexistent/c.h5" -spam_checkpoint /nonexistent/c.h5 -spam_checkpoint_every 5)

# The global slots (carrier records) through a checkpoint at step 50, restarted on 1 and on 2 ranks
spam_add_test(global_slots_checkpoint 1 test_global ${P36} -ts_max_steps 100 -compare ${REGDIR}/periodic36.state -checkpoint ${CMAKE_CURRENT_BINARY_DIR}/global_slots.h5 -checkpoint_at 50)
set_tests_properties(global_slots_checkpoint PROPERTIES FIXTURES_SETUP global_ckpt)
foreach(n 1 2)
  spam_add_test(global_slots_restart_n${n} ${n} test_global ${P36} -ts_max_steps 100 -compare ${REGDIR}/periodic36.state -spam_restart ${CMAKE_CURRENT_BINARY_DIR}/global_slots.h5)
  set_tests_properties(global_slots_restart_n${n} PROPERTIES FIXTURES_REQUIRED global_ckpt)
endforeach()
spam_bad(checkpoint_ensemble "-spam_checkpoint ens.h5: an ensemble (-spam_ensemble 2) is not checkpointed" -spam_checkpoint ens.h5 -spam_ensemble 2)
spam_ckpt(kill_mpi2 2 --kill --ranks 2 --every 200 --steps 6000 --figures -- -options_file ${SPAM_SCENES}/couette.opts)

# SIGINT/SIGTERM stop a run cleanly after the present step (sim/signals.c): exit status, whole summary ("stopped"),
# output and final checkpoint at that step, and a restart from it bit for bit with an uninterrupted run; on 2
# ranks with the signal to mpiexec (which sends SIGTERM to every rank) and to one rank only (no deadlock).
set(SIGSTOP ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/signal_stop.py --driver $<TARGET_FILE:spam_driver> --workdir ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME signal_int_serial COMMAND ${SIGSTOP} --name sig_int --signal INT -- ${P36} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
add_test(NAME signal_term_mpi2 COMMAND ${SIGSTOP} --name sig_term2 --mpiexec ${MPIEXEC_EXECUTABLE} --ranks 2 --signal TERM -- ${P36} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
add_test(NAME signal_one_rank_mpi2 COMMAND ${SIGSTOP} --name sig_rank2 --mpiexec ${MPIEXEC_EXECUTABLE} --ranks 2 --target rank --signal INT -- ${P36} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(signal_int_serial signal_term_mpi2 signal_one_rank_mpi2 PROPERTIES ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1" PASS_REGULAR_EXPRESSION "OK")
set_tests_properties(signal_term_mpi2 signal_one_rank_mpi2 PROPERTIES PROCESSORS 2)

# An unstable run's post-mortem (monitor/stability.c, sim/solve.c): exit 3, the summary names the step, the particle
# (id), the quantity and its value, checked against FILE.unstable.h5 (the state at that step), beside the last good
# -spam_checkpoint FILE.h5, untouched; one case per verdict.
set(POSTM ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/unstable_postmortem.py --driver $<TARGET_FILE:spam_driver> --workdir ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME postmortem_wall COMMAND ${POSTM} --name pm_wall --reason 3 --quantity y --every 100 -- -options_file ${SPAM_SCENES}/couette.opts -spam_blowup_energy 1e300 -spam_wall_velocity 30,0 -ts_max_steps 3000 WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
add_test(NAME postmortem_growth COMMAND ${POSTM} --name pm_growth --reason 1 --quantity E --every 1 -- ${P36} -spam_blowup_energy 1e-12 -ts_max_steps 100 WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
add_test(NAME postmortem_balance COMMAND ${POSTM} --name pm_balance --reason 1 --quantity energy_balance_residual -- -options_file ${SPAM_SCENES}/heatflow.opts -ts_dt 3 -ts_max_steps 100 WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
add_test(NAME postmortem_negative_e COMMAND ${POSTM} --name pm_eos --reason 5 --quantity e -- ${P36} -spam_e0 1e-2 -spam_kinetic_energy 36 -ts_dt 0.5 -ts_max_steps 100 WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
add_test(NAME postmortem_skin COMMAND ${POSTM} --name pm_skin --reason 4 --quantity speed -- -options_file ${SPAM_SCENES}/shocktube.opts -spam_blowup_energy 1e300 -ts_dt 1 -ts_max_steps 100 WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
add_test(NAME postmortem_nan_energy COMMAND ${POSTM} --name pm_nan --reason 2 --quantity E -- -options_file ${SPAM_SCENES}/couette.opts -spam_wall_velocity 1e300,0 -ts_max_steps 100 WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
add_test(NAME postmortem_wall_mpi2 COMMAND ${POSTM} --name pm_wall2 --mpiexec ${MPIEXEC_EXECUTABLE} --ranks 2 --reason 3 --quantity y --every 100 -- -options_file ${SPAM_SCENES}/couette.opts -spam_blowup_energy 1e300 -spam_wall_velocity 30,0 -ts_max_steps 3000 WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(postmortem_wall postmortem_growth postmortem_balance postmortem_negative_e postmortem_skin postmortem_nan_energy postmortem_wall_mpi2 PROPERTIES PASS_REGULAR_EXPRESSION "OK" ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
set_tests_properties(postmortem_wall_mpi2 PROPERTIES PROCESSORS 2)

# The bounded energy series (monitor/energy.c): a run far past -spam_energy_series_max against the unbounded series:
# drift and maxima exact, the internal energy's moments and fit within the stated bands, the series bounded and evenly
# spaced; a restart past the bound continues bit for bit, state, figures and series.
add_test(NAME energy_series_bound COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/energy_series_bound.py $<TARGET_FILE:spam_driver> 64 20000 -- ${P36} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
add_test(NAME energy_series_bound_walls COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/energy_series_bound.py $<TARGET_FILE:spam_driver> 16 3000 -- -options_file ${SPAM_SCENES}/couette.opts -spam_average_after 10 WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(energy_series_bound energy_series_bound_walls PROPERTIES PASS_REGULAR_EXPRESSION "OK")
spam_ckpt(series_bound 1 --steps 400 --figures -- ${P36} -spam_energy_series_max 16)
spam_ckpt(series_bound_kill 1 --kill --every 500 --steps 6000 --figures -- ${P36} -spam_energy_series_max 32)
spam_bad(energy_series_max "-spam_energy_series_max must be at least 16, got 3" -spam_energy_series_max 3)

# The reference columns follow the run's parameters: the continuum's value computed from them (monitor/theory.c) or
# dropped, the seed's flagged where its -spam_ref_<figure>_at differs from the run (monitor/references.c)
foreach(case couette_shipped couette_eta couette_walls heatflow_shipped heatflow_kappa heatflow_walls hybrid_drops theory_given periodic36_h25 dense_md_state bad_at)
  add_test(NAME refs_${case} COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/reference_columns.py $<TARGET_FILE:spam_driver> ${case} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(refs_${case} PROPERTIES PASS_REGULAR_EXPRESSION "^OK")
endforeach()
