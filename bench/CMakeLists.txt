# mapmaker-bench: kernel timings in ns per sample beside their floors.
# The commit header's target is experiments/CMakeLists.txt's.
string(TOUPPER "${CMAKE_BUILD_TYPE}" _bt)
set(MAPMAKER_FLAGS "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_bt}}")
if(MAPMAKER_NATIVE)
  string(APPEND MAPMAKER_FLAGS " -march=native")
endif()

add_executable(mapmaker-bench bench_main.cpp fft_layouts.cpp kernels.cpp memory_rows.cpp timer.cpp)
add_dependencies(mapmaker-bench mapmaker_commit_header)
target_include_directories(mapmaker-bench PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_compile_definitions(mapmaker-bench PRIVATE MAPMAKER_FLAGS="${MAPMAKER_FLAGS}"
  MAPMAKER_SOURCE_ROOT="${MAPMAKER_SOURCE_ROOT}" MAPMAKER_MPIEXEC="${MPIEXEC_EXECUTABLE}")
target_link_libraries(mapmaker-bench PRIVATE mapmaker_experiments mapmaker_warnings)
