# The build's commit, looked up at every build (not only at configure time),
# so each run, benchmark and report names the code that produced it.
add_custom_target(mapmaker_commit_header
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/generated/mapmaker_commit.hpp
          -P ${PROJECT_SOURCE_DIR}/cmake/WriteCommit.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/mapmaker_commit.hpp)

add_library(mapmaker_experiments
  cli.cpp
  run/all_or_none.cpp
  run/build_commit.cpp
  run/memory_estimate.cpp
  run/memory_guard.cpp
  run/memory_phases.cpp
  io/npy_file.cpp
  spec/parse_spec.cpp
  run/preconditioner_setup.cpp
  run/problem.cpp
  io/problem_export.cpp
  io/import_counts.cpp
  io/input_file.cpp
  io/problem_import.cpp
  run/progress.cpp
  io/file_digest.cpp
  io/fault_injection.cpp
  io/captured_stderr.cpp
  io/fits_maps.cpp
  io/folder_lock.cpp
  modes/inputs_figure.cpp
  modes/noise_filter_figure.cpp
  modes/noise_fit_table.cpp
  io/output_files.cpp
  io/output_staging.cpp
  run/peak_memory.cpp
  run/run_data.cpp
  run/make_scan.cpp
  run/map_products.cpp
  run/run_journal.cpp
  run/run_maps.cpp
  run/series_parts.cpp
  run/simulated_share.cpp
  run/sky_at_pixels.cpp
  run/runner.cpp
  run/solve_run.cpp
  run/scan_coverage.cpp
  modes/sizes_table.cpp
  run/sky_cache.cpp
  spec/thread_count.cpp
  run/time_domain_arrays.cpp
  spec/spec_hash.cpp
  spec/sweep_axes.cpp
  spec/knee_frequencies.cpp
  io/tsv_table.cpp
  run/validate_problem.cpp
  spec/yaml_section.cpp
  spec/yaml_tree.cpp)
target_include_directories(mapmaker_experiments PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(mapmaker_experiments PRIVATE ${CMAKE_BINARY_DIR}/generated)
add_dependencies(mapmaker_experiments mapmaker_commit_header)
target_compile_definitions(mapmaker_experiments PRIVATE
  MAPMAKER_VERSION="${PROJECT_VERSION}"
  MAPMAKER_SOURCE_ROOT="${MAPMAKER_SOURCE_ROOT}")
target_link_libraries(mapmaker_experiments
  PUBLIC mapmaker_sim mapmaker_solver mapmaker_plots ${MAPMAKER_YAML_TARGET} spdlog::spdlog
  PRIVATE mapmaker_warnings)

add_executable(mapmaker mapmaker_main.cpp)
target_link_libraries(mapmaker PRIVATE mapmaker_experiments mapmaker_warnings)
