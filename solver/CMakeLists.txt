add_library(mapmaker_solver
  band_toeplitz.cpp
  block_diagonal.cpp
  coarse_basis.cpp
  coarse_gain.cpp
  coarse_solve.cpp
  coarse_space.cpp
  fft_plans.cpp
  float_columns.cpp
  inverse_noise.cpp
  pcg.cpp
  pixel_domain.cpp
  pointing.cpp
  pointing_avx512.cpp
  pointing_kernels.cpp
  pixel_runs.cpp
  pointing_builder.cpp
  mpi_communicator.cpp
  gram_schmidt.cpp
  ritz.cpp
  ritz_accumulator.cpp
  marginal_samples.cpp
  system_matrix.cpp
  tridiagonal_eigen.cpp
  two_level.cpp
  deflated_restart.cpp
  deflation_guard.cpp)
target_include_directories(mapmaker_solver PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mapmaker_solver
  PUBLIC mapmaker_fftw Eigen3::Eigen OpenMP::OpenMP_CXX MPI::MPI_CXX
  PRIVATE mapmaker_warnings)
# Its kernels must be bit for bit the scalar ones: no fused multiply-adds.
set_source_files_properties(pointing_avx512.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
