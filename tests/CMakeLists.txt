# The test suite mirrors the library's modules: tests/<module>/tests.cmake adds that module's
# GoogleTest executables with scanmend_add_test().
include(GoogleTest)

add_library(scanmend_test_support STATIC support/data_path.cpp support/fixtures.cpp
                                          support/reader_testing.cpp)
target_include_directories(scanmend_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(scanmend_test_support PUBLIC scanmend_core GTest::gtest)
target_compile_definitions(scanmend_test_support PRIVATE
  SCANMEND_DEFAULT_DATA_DIR="${SCANMEND_DATA_DIR}"
  SCANMEND_TEST_ASSETS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/assets")

# scanmend_add_test(<name> SOURCES ... DEPENDS ...): one test executable, its cases in CTest.
function(scanmend_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE scanmend_test_support ${ARG_DEPENDS} GTest::gtest_main)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

foreach(module core io spatial geometry render detect select align fill serve cli e2e install)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/tests.cmake)
    include(${module}/tests.cmake)
  endif()
endforeach()
