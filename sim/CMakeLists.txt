add_library(mapmaker_sim
  circle_scan.cpp
  cmb_sky.cpp
  detector.cpp
  grid_scan.cpp
  noise.cpp
  noise_fit.cpp
  observation.cpp
  polariser.cpp
  sample_flags.cpp
  scan.cpp)
target_include_directories(mapmaker_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mapmaker_sim
  PUBLIC PkgConfig::HEALPIX PkgConfig::CFITSIO
  PRIVATE mapmaker_fftw Eigen3::Eigen OpenMP::OpenMP_CXX mapmaker_warnings)
