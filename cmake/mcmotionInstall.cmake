# Install rules and the package config for find_package(mcmotion CONFIG).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(TARGETS mcmotion EXPORT mcmotionTargets)
install(DIRECTORY include/mcmotion DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT mcmotionTargets NAMESPACE mcmotion::
        DESTINATION ${CMAKE_INSTALL_DATADIR}/mcmotion/cmake)
configure_package_config_file(cmake/mcmotionConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/mcmotionConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_DATADIR}/mcmotion/cmake)
# Header-only: the version check must not compare pointer sizes.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/mcmotionConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mcmotionConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/mcmotionConfigVersion.cmake
              ${CMAKE_CURRENT_SOURCE_DIR}/cmake/mcmotionIpopt.cmake
        DESTINATION ${CMAKE_INSTALL_DATADIR}/mcmotion/cmake)
