# libFuzzer targets: every fuzz/fuzz_<name>.cpp becomes an executable fuzz_<name>. Needs clang
# (configure with -DCMAKE_CXX_COMPILER=clang++ -DSCANMEND_BUILD_FUZZERS=ON; scripts/fuzz does).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SCANMEND_BUILD_FUZZERS needs clang (libFuzzer); configure with "
                      "-DCMAKE_CXX_COMPILER=clang++")
endif()

set(SCANMEND_FUZZ_SANITIZERS address,undefined)
# The library itself is instrumented for coverage and checked by the sanitizers, or the fuzzer
# would explore it blind; -fno-sanitize-recover makes every UBSan report a crash.
foreach(lib scanmend_core scanmend_io)
  if(TARGET ${lib})
    target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link,${SCANMEND_FUZZ_SANITIZERS}
                                          -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  endif()
endforeach()

file(GLOB SCANMEND_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(source IN LISTS SCANMEND_FUZZ_SOURCES)
  get_filename_component(target ${source} NAME_WE)
  add_executable(${target} ${source})
  target_link_libraries(${target} PRIVATE scanmend_io)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer,${SCANMEND_FUZZ_SANITIZERS}
                                           -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,${SCANMEND_FUZZ_SANITIZERS})
endforeach()
