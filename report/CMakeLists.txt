# mapmaker-report: docs/reproduction.md from the paper studies' results, and
# docs/regime.md from the regime map's (--regime).
add_library(mapmaker_report
  bandwidth_section.cpp
  convergence_plot.cpp
  convergence_sections.cpp
  inputs_sections.cpp
  markdown.cpp
  paper_regime_sections.cpp
  paper_size_fig3.cpp
  paper_size_sections.cpp
  paper_size_study.cpp
  regime_analysis.cpp
  regime_citation.cpp
  regime_plots.cpp
  regime_points.cpp
  regime_report.cpp
  residual_levels.cpp
  run_times.cpp
  runs.cpp
  scaling_sections.cpp
  section.cpp
  tsv_reader.cpp)
target_include_directories(mapmaker_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mapmaker_report PUBLIC mapmaker_plots PkgConfig::HEALPIX PRIVATE ${MAPMAKER_YAML_TARGET} mapmaker_warnings)

add_executable(mapmaker-report report_main.cpp)
add_dependencies(mapmaker-report mapmaker_commit_header)
target_include_directories(mapmaker-report PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(mapmaker-report PRIVATE mapmaker_report mapmaker_warnings)
