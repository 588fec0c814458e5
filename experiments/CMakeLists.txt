add_library(mapmaker_experiments
  cli.cpp
  memory_estimate.cpp
  memory_guard.cpp
  npy_file.cpp
  parse_spec.cpp
  preconditioner_setup.cpp
  problem.cpp
  problem_export.cpp
  problem_import.cpp
  progress.cpp
  file_digest.cpp
  fault_injection.cpp
  fits_maps.cpp
  folder_lock.cpp
  inputs_figure.cpp
  noise_filter_figure.cpp
  output_files.cpp
  output_staging.cpp
  peak_memory.cpp
  run_data.cpp
  run_journal.cpp
  runner.cpp
  scan_coverage.cpp
  sizes_table.cpp
  sky_cache.cpp
  thread_count.cpp
  time_domain_arrays.cpp
  spec_hash.cpp
  tsv_table.cpp
  validate_problem.cpp
  yaml_section.cpp)
target_include_directories(mapmaker_experiments PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(mapmaker_experiments PRIVATE
  MAPMAKER_VERSION="${PROJECT_VERSION}"
  MAPMAKER_SOURCE_ROOT="${MAPMAKER_SOURCE_ROOT}")
target_link_libraries(mapmaker_experiments
  PUBLIC mapmaker_sim mapmaker_solver mapmaker_plots ${MAPMAKER_YAML_TARGET} spdlog::spdlog
  PRIVATE mapmaker_warnings)

add_executable(mapmaker mapmaker_main.cpp)
target_link_libraries(mapmaker PRIVATE mapmaker_experiments mapmaker_warnings)
