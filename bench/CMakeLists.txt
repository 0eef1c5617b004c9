# Google Benchmark micro-benchmarks mirroring the modules: bench/<module>/bench.cmake.
function(scanmend_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPENDS} benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE SCANMEND_DEFAULT_DATA_DIR="${SCANMEND_DATA_DIR}")
endfunction()

foreach(module io spatial geometry render detect select align fill)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/bench.cmake)
    include(${module}/bench.cmake)
  endif()
endforeach()
