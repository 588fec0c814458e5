# GoogleTest suites mirroring the source folders. Labels: `unit` (default, fast),
# `cli` (runs build/bin/mapmaker end to end), `regression` (iteration counts against
# tests/regression/baseline.tsv). Heavy studies carry the `study`
# label and are excluded from the default run (see README).
include(GoogleTest)

function(mapmaker_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main mapmaker_warnings)
  target_compile_definitions(${name} PRIVATE MAPMAKER_SOURCE_ROOT="${PROJECT_SOURCE_DIR}"
                                             MAPMAKER_BINARY="$<TARGET_FILE:mapmaker>")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS "${T_LABELS}" DISCOVERY_TIMEOUT 60)
endfunction()

mapmaker_test(solver_tests
  SOURCES
    solver/band_toeplitz_test.cpp
    solver/block_diagonal_test.cpp
    solver/inverse_noise_test.cpp
    solver/pcg_test.cpp
    solver/pixel_domain_test.cpp
    solver/float_columns_test.cpp
    solver/pointing_test.cpp
    solver/pointing_builder_test.cpp
    solver/pixel_runs_test.cpp
    solver/system_matrix_test.cpp
    solver/coarse_solve_test.cpp
    solver/two_level_test.cpp
    solver/deflated_start_test.cpp
    solver/deflation_guard_test.cpp
    solver/coarse_basis_test.cpp
    solver/deflated_restart_test.cpp
    solver/tridiagonal_eigen_test.cpp
    solver/ritz_test.cpp
    solver/ritz_accumulator_test.cpp
    solver/flagged_samples_test.cpp
    solver/gram_schmidt_test.cpp
  LIBS mapmaker_solver)

# MPI_Init in a test process: labelled mpi, so that the sanitized run checks
# it without leak detection (Open MPI's own allocations).
mapmaker_test(mpi_error_tests
  SOURCES solver/mpi_error_test.cpp
  LIBS mapmaker_solver
  LABELS mpi)

mapmaker_test(sim_tests
  SOURCES
    sim/circle_scan_test.cpp
    sim/cmb_sky_test.cpp
    sim/detector_test.cpp
    sim/grid_scan_test.cpp
    sim/noise_test.cpp
    sim/observation_test.cpp
    sim/polariser_test.cpp
    sim/scan_split_test.cpp
    sim/sample_flags_test.cpp
    sim/noise_fit_test.cpp
  LIBS mapmaker_sim)
# The noise test takes periodograms with FFTW directly (mapmaker_sim links it privately).
target_link_libraries(sim_tests PRIVATE mapmaker_fftw)

# The schedules against the solver's own exclusion rule.
mapmaker_test(schedule_tests
  SOURCES sim/schedule_coverage_test.cpp
  LIBS mapmaker_sim mapmaker_solver)

mapmaker_test(experiments_tests
  SOURCES
    experiments/fits_maps_test.cpp
    experiments/knee_frequencies_test.cpp
    experiments/make_scan_test.cpp
    experiments/import_counts_test.cpp
    experiments/input_file_test.cpp
    experiments/memory_estimate_test.cpp
    experiments/memory_phases_test.cpp
    experiments/npy_file_test.cpp
    experiments/parse_spec_test.cpp
    experiments/run_journal_test.cpp
    experiments/simulated_share_test.cpp
    experiments/sky_at_pixels_test.cpp
    experiments/spec_hash_test.cpp
    experiments/thread_count_test.cpp
    experiments/tsv_table_test.cpp
  LIBS mapmaker_experiments)

mapmaker_test(plots_tests
  SOURCES
    plots/healpix_image_test.cpp
    plots/map_colours_test.cpp
    plots/map_projection_test.cpp
    plots/map_raster_test.cpp
  LIBS mapmaker_plots)
# The raster tests build maps with HEALPix directly (mapmaker_plots links it privately).
target_link_libraries(plots_tests PRIVATE PkgConfig::HEALPIX)

mapmaker_test(report_tests
  SOURCES report/report_test.cpp report/paper_size_test.cpp report/paper_regime_test.cpp report/regime_test.cpp
  LIBS mapmaker_report)

mapmaker_test(cli_tests
  SOURCES
    experiments/bad_data_test.cpp
    experiments/cli_test.cpp
    experiments/crash_safety_test.cpp
    experiments/fault_injection_test.cpp
    experiments/problem_export_test.cpp
    experiments/real_data_test.cpp
    experiments/resume_test.cpp
    experiments/sky_release_test.cpp
  LIBS mapmaker_experiments
  LABELS cli)
add_dependencies(cli_tests mapmaker)

# numpy reads an export and checks its shapes and d = P x (noise off); skipped
# (exit 77) where python3 with numpy is missing.
add_test(NAME NumpyReadsAnExport
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/experiments/numpy_export.sh $<TARGET_FILE:mapmaker>
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(NumpyReadsAnExport PROPERTIES LABELS cli SKIP_RETURN_CODE 77)

# The benchmark tool itself runs and writes its table (a smoke test; its
# timings are not asserted: speed is measured in benchmarks, not tests).
add_test(NAME BenchQuickWritesItsTable
  COMMAND bash -c "set -e; command -v python3 >/dev/null || exit 77; d=$(mktemp -d); '$<TARGET_FILE:mapmaker-bench>' --quick --repeats 1 --planning estimate --out \"$d\" >/dev/null; grep -q '^A\\*x	IQU threads=1' \"$d/bench.tsv\"; awk -F'\\t' 'NR>1 && $6 !~ /^[0-9.e+-]+$/ {exit 1}' \"$d/bench.tsv\"; rm -rf \"$d\"")
set_tests_properties(BenchQuickWritesItsTable PROPERTIES LABELS bench)

# Processes against one process, through mpirun (issue 5): label mpi.
add_test(NAME MpiResultsDoNotDependOnTheProcessCount
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_equivalence.sh ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:mapmaker>
          ${PROJECT_SOURCE_DIR})
set_tests_properties(MpiResultsDoNotDependOnTheProcessCount PROPERTIES LABELS mpi TIMEOUT 900)

# Every subcommand, help text and error path ends under mpirun -np 1, 2 and 3,
# saying what it says once (issue 16); each case has its own 60 s timeout.
add_test(NAME EveryCommandIsCollectiveSafeUnderMpirun
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/collective_safety.sh ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:mapmaker>)
set_tests_properties(EveryCommandIsCollectiveSafeUnderMpirun PROPERTIES LABELS mpi TIMEOUT 600)

# The Slurm batch script, with a stand-in srun over mpirun. scripts/scaling.sh
# runs build/bin/mapmaker of the source tree, so the test needs that build.
add_test(NAME ScalingSlurmScriptRunsAndResumes
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/scaling_slurm_test.sh ${MPIEXEC_EXECUTABLE} ${PROJECT_SOURCE_DIR})
set_tests_properties(ScalingSlurmScriptRunsAndResumes PROPERTIES LABELS mpi TIMEOUT 600)

# Regression benchmarks (docs/regression.md): small fixed-seed experiments whose
# iteration counts, converged flags and dim Z must equal tests/regression/baseline.tsv
# (refresh: scripts/refresh_regression_baseline.sh). Time per iteration is
# appended to build/regression/timings.tsv and not asserted. Label regression,
# part of the default `ctest -LE study` run.
foreach(key grid circles intensity schedules)
  add_test(NAME RegressionIterationsMatchTheBaseline.${key}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/regression/regression.sh check $<TARGET_FILE:mapmaker>
            ${CMAKE_CURRENT_SOURCE_DIR}/regression/baseline.tsv ${CMAKE_BINARY_DIR}/regression/timings.tsv
            $<CONFIG> ${CMAKE_CURRENT_SOURCE_DIR}/regression/${key}.yaml)
  set_tests_properties(RegressionIterationsMatchTheBaseline.${key} PROPERTIES LABELS regression TIMEOUT 120)
endforeach()

# Issue 15: the a priori two-level solve never stalls where M_BD converges
# (issue 28 added the seed-4 grid, where A-DEF2's Zᵀ r used to drift, and a
# first-PCG a posteriori space with ghost Ritz vectors).
foreach(key grid_intensity grid_fast_fknee5 small_circles_medium grid_intensity_seed4 ghost_ritz_vectors)
  add_test(NAME TwoLevelNeverLosesToMbd.${key}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/two_level/never_loses.sh $<TARGET_FILE:mapmaker>
            ${CMAKE_CURRENT_SOURCE_DIR}/two_level/${key}.yaml
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(TwoLevelNeverLosesToMbd.${key} PROPERTIES LABELS regression TIMEOUT 300)
endforeach()

# Issue 28's battery (tests/two_level/battery.py): 44 problems drawn by seed
# and two fixed ones (the seed-4 grid, the slow polariser's identical
# repetitions), each solved with M_BD and every two-level coarse space in
# several round-off paths (float32/float64 storage, two FFT block lengths,
# 1 and 2 threads). Label battery (`ctest -L battery`, about 12 minutes on
# 2 cores): outside scripts/test.sh's run and the sanitized one; CI (.ci/run)
# runs it after scripts/test.sh (docs/two_level.md, "In finite precision").
foreach(shard 0-10 11-21 22-32 33-43)
  add_test(NAME TwoLevelBatteryNeverLosesNorHangsOnRoundOff.${shard}
    COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/two_level/battery.py $<TARGET_FILE:mapmaker> --problems ${shard}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  # 1800 s: shard 11-21 holds p17 (M_BD 1778 iterations), 480 s alone on
  # an idle 2-core machine (2026-12-25); 1200 s was hit with a build beside it.
  set_tests_properties(TwoLevelBatteryNeverLosesNorHangsOnRoundOff.${shard} PROPERTIES LABELS battery TIMEOUT 1800)
endforeach()
add_test(NAME TwoLevelBatteryNeverLosesNorHangsOnRoundOff.fixed
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/two_level/battery.py $<TARGET_FILE:mapmaker> --problems "" --fixed
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(TwoLevelBatteryNeverLosesNorHangsOnRoundOff.fixed PROPERTIES LABELS battery TIMEOUT 1200)
