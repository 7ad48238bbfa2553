# make install: the libraries, their public headers, the tools, and an exported
# CMake package, so other programs can find_package(octex) and link octex::octex.
include(CMakePackageConfigHelpers)
install(TARGETS octex_core octex_subdiv octex EXPORT octexTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set(OCTEX_INSTALLED_TOOLS ${OCTEX_TOOLS})
install(TARGETS ${OCTEX_INSTALLED_TOOLS} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# version.h is generated (below); its template stays out.
install(DIRECTORY lib/include/ formats/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  PATTERN "*.in" EXCLUDE)
install(FILES ${PROJECT_BINARY_DIR}/lib/include/octex/version.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/octex)
install(EXPORT octexTargets NAMESPACE octex:: FILE octexTargets.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/octex)
configure_package_config_file(cmake/octexConfig.cmake.in
  ${PROJECT_BINARY_DIR}/octexConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/octex)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/octexConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/octexConfig.cmake ${PROJECT_BINARY_DIR}/octexConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/octex)
