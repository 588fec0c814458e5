# All dependencies come from Debian's packages (see README, "Dependencies").
find_package(PkgConfig REQUIRED)

# Open MPI. Skip the deprecated C++ bindings.
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI REQUIRED COMPONENTS CXX)
find_package(OpenMP REQUIRED COMPONENTS CXX)

# FFTW3 (double) and its OpenMP threads library. There is no .pc file for the
# threads library; fftw3_omp and fftw3_threads both define fftw_init_threads, so
# only one is linked.
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
find_library(FFTW3_OMP_LIBRARY NAMES fftw3_omp REQUIRED HINTS ${FFTW3_LIBRARY_DIRS})
add_library(mapmaker_fftw INTERFACE)
target_link_libraries(mapmaker_fftw INTERFACE ${FFTW3_OMP_LIBRARY} PkgConfig::FFTW3)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# HEALPix C++ (GPL-2.0-or-later) and CFITSIO.
pkg_check_modules(HEALPIX REQUIRED IMPORTED_TARGET healpix_cxx)
pkg_check_modules(CFITSIO REQUIRED IMPORTED_TARGET cfitsio)

# yaml-cpp 0.7 exports the plain target name.
find_package(yaml-cpp REQUIRED)
if(TARGET yaml-cpp::yaml-cpp)
  set(MAPMAKER_YAML_TARGET yaml-cpp::yaml-cpp)
else()
  set(MAPMAKER_YAML_TARGET yaml-cpp)
endif()

find_package(spdlog REQUIRED)

find_program(GNUPLOT_EXECUTABLE gnuplot)
if(NOT GNUPLOT_EXECUTABLE)
  message(WARNING "gnuplot not found: experiments will write tables but no plots")
  set(GNUPLOT_EXECUTABLE gnuplot)
endif()

if(MAPMAKER_BUILD_TESTS)
  find_package(GTest CONFIG REQUIRED)
endif()
