# One static library per pipeline stage, each linking only the stages it stands on; the exported
# scanmend::scanmend links them all. Module targets are named scanmend_<module>.
set(SCANMEND_MODULE_TARGETS "" PARENT_SCOPE)

function(scanmend_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  set(target scanmend_${name})
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(scanmend::${name} ALIAS ${target})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  target_link_libraries(${target} PUBLIC ${ARG_DEPENDS})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  set(SCANMEND_MODULE_TARGETS ${SCANMEND_MODULE_TARGETS} ${target} PARENT_SCOPE)
endfunction()

# In dependency order. Each module's folder lists its sources in sources.cmake.
set(SCANMEND_MODULES core io spatial geometry render detect select align fill serve)
foreach(module IN LISTS SCANMEND_MODULES)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/sources.cmake)
    include(${module}/sources.cmake)
  endif()
endforeach()
set(SCANMEND_MODULE_TARGETS ${SCANMEND_MODULE_TARGETS} PARENT_SCOPE)

add_library(scanmend_lib INTERFACE)
add_library(scanmend::scanmend ALIAS scanmend_lib)
target_link_libraries(scanmend_lib INTERFACE ${SCANMEND_MODULE_TARGETS})
set_target_properties(scanmend_lib PROPERTIES EXPORT_NAME scanmend)
