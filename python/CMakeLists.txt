# The Python module `mapmaker` (docs/python.md): the same libraries as the CLI,
# bound with pybind11 for numpy arrays and mpi4py communicators. Built with
# Debian's pybind11-dev for the interpreter that has python3-numpy; when either
# is missing the rest of the suite still configures and builds without it.

# The interpreter: the first candidate that imports numpy (a pyenv shim on
# the PATH may lack Debian's python3-numpy, /usr/bin/python3 has it).
if(NOT Python_EXECUTABLE)
  find_program(MAPMAKER_PATH_PYTHON python3)
  foreach(candidate ${MAPMAKER_PATH_PYTHON} /usr/bin/python3)
    execute_process(COMMAND ${candidate} -c "import numpy, pybind11"
                    RESULT_VARIABLE has_numpy OUTPUT_QUIET ERROR_QUIET)
    if(has_numpy EQUAL 0)
      set(Python_EXECUTABLE ${candidate} CACHE FILEPATH "Interpreter the Python module is built for")
      break()
    endif()
  endforeach()
endif()
if(NOT Python_EXECUTABLE)
  message(STATUS "mapmaker Python module: off (no python3 with numpy and pybind11; "
                 "Debian: apt-get install python3-numpy python3-pybind11 pybind11-dev)")
  return()
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python COMPONENTS Interpreter Development.Module QUIET)
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND OR NOT Python_Development.Module_FOUND)
  message(STATUS "mapmaker Python module: off (pybind11 or the Python headers not found; "
                 "Debian: apt-get install pybind11-dev python3-dev)")
  return()
endif()
message(STATUS "mapmaker Python module: on, for ${Python_EXECUTABLE} (${Python_VERSION})")

# A shared module links the static libraries: they must be position independent.
set_target_properties(mapmaker_experiments mapmaker_sim mapmaker_solver mapmaker_plots
                      PROPERTIES POSITION_INDEPENDENT_CODE ON)

pybind11_add_module(mapmaker_python MODULE
  array_problem.cpp
  array_solver.cpp
  array_views.cpp
  experiment_bindings.cpp
  export_solve.cpp
  module.cpp
  mpi_comm.cpp
  noise_fit_bindings.cpp
  progress_observer.cpp
  result_bindings.cpp
  solve_bindings.cpp
  solve_checks.cpp
  solve_session.cpp
  solver_options.cpp
  yaml_from_python.cpp)
set_target_properties(mapmaker_python PROPERTIES
  OUTPUT_NAME mapmaker
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_compile_definitions(mapmaker_python PRIVATE MAPMAKER_SOURCE_ROOT="${MAPMAKER_SOURCE_ROOT}")
target_link_libraries(mapmaker_python PRIVATE mapmaker_experiments mapmaker_warnings)

set(MAPMAKER_PYTHON_DIR ${CMAKE_BINARY_DIR}/python PARENT_SCOPE)

if(MAPMAKER_BUILD_TESTS)
  # The pytest suite (tests/python): against the CLI of this build, bit for
  # bit, and under mpirun. Skipped (77) where pytest is missing.
  add_test(NAME PythonModuleMatchesTheCli.tests_python
    COMMAND bash ${PROJECT_SOURCE_DIR}/tests/python/run_pytest.sh ${Python_EXECUTABLE} ${CMAKE_BINARY_DIR}/python
            $<TARGET_FILE:mapmaker> ${MPIEXEC_EXECUTABLE}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(PythonModuleMatchesTheCli.tests_python PROPERTIES LABELS "python;mpi" TIMEOUT 300 SKIP_RETURN_CODE 77)
  add_dependencies(mapmaker_python mapmaker)
endif()
