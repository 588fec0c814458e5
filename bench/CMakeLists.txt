# mapmaker-bench: kernel timings in ns per sample beside their floors.
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE MAPMAKER_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT MAPMAKER_COMMIT)
  set(MAPMAKER_COMMIT unknown)
endif()
string(TOUPPER "${CMAKE_BUILD_TYPE}" _bt)
set(MAPMAKER_FLAGS "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_bt}}")
if(MAPMAKER_NATIVE)
  string(APPEND MAPMAKER_FLAGS " -march=native")
endif()

add_executable(mapmaker-bench bench_main.cpp kernels.cpp timer.cpp)
target_compile_definitions(mapmaker-bench PRIVATE
  MAPMAKER_COMMIT="${MAPMAKER_COMMIT}" MAPMAKER_FLAGS="${MAPMAKER_FLAGS}"
  MAPMAKER_SOURCE_ROOT="${MAPMAKER_SOURCE_ROOT}")
target_link_libraries(mapmaker-bench PRIVATE mapmaker_experiments mapmaker_warnings)
