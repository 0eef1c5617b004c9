# Install rules and an exported CMake package: find_package(scanmend) gives scanmend::scanmend.
include(CMakePackageConfigHelpers)

install(DIRECTORY include/scanmend DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS ${SCANMEND_MODULE_TARGETS} scanmend_lib
        EXPORT scanmendTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT scanmendTargets NAMESPACE scanmend::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/scanmend)

configure_package_config_file(cmake/scanmendConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/scanmendConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/scanmend)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/scanmendConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/scanmendConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/scanmendConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/scanmend)
