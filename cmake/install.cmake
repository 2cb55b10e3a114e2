# What `cmake --install` puts where, and the package other projects find:
#   find_package(imutrack 0.2 REQUIRED COMPONENTS tracker)   # or logs, bags, drivers, calibration, ...
#   target_link_libraries(app PRIVATE imutrack::tracker)
# Each library is its own export set, so a project that asks for the tracker needs Eigen alone.
include(CMakePackageConfigHelpers)
set(IMUTRACK_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/imutrack)

if(IMUTRACK_TRACKER_ONLY)
  set(imutrack_components tracker)
else()
  set(imutrack_components tracker logs bags drivers calibration replay daemon)
endif()
# Three install components, which are also the Debian packages (cmake/package.cmake):
#   runtime      the imutrack command, its man pages and completion, data, docs, service files
#   development  the libraries, headers, CMake package and pkg-config file
#   python       the Python module (python/CMakeLists.txt)
foreach(component IN LISTS imutrack_components)
  install(TARGETS imutrack_${component} EXPORT imutrack_${component}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${component}/include/ TYPE INCLUDE
          COMPONENT development)
  install(EXPORT imutrack_${component} NAMESPACE imutrack:: DESTINATION ${IMUTRACK_CMAKE_DIR}
          FILE imutrack-${component}-targets.cmake COMPONENT development)
endforeach()
install(FILES ${IMUTRACK_GENERATED_INCLUDE_DIR}/imutrack/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/imutrack COMPONENT development)

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/imutrack-config.cmake.in
                              ${PROJECT_BINARY_DIR}/imutrack-config.cmake
                              INSTALL_DESTINATION ${IMUTRACK_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/imutrack-config-version.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/imutrack-config.cmake
              ${PROJECT_BINARY_DIR}/imutrack-config-version.cmake
        DESTINATION ${IMUTRACK_CMAKE_DIR} COMPONENT development)

# pkg-config for the tracker, for builds that do not use CMake. The prefix is found from where the
# .pc file lies (${pcfiledir}), so the file holds wherever the tree is installed or unpacked.
file(RELATIVE_PATH IMUTRACK_PC_TO_PREFIX "/prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/prefix")
string(REGEX REPLACE "/$" "" IMUTRACK_PC_TO_PREFIX "${IMUTRACK_PC_TO_PREFIX}")
configure_file(${PROJECT_SOURCE_DIR}/cmake/imutrack-tracker.pc.in
               ${PROJECT_BINARY_DIR}/imutrack-tracker.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/imutrack-tracker.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT development)

if(IMUTRACK_TRACKER_ONLY)
  install(FILES ${PROJECT_SOURCE_DIR}/LICENSE ${PROJECT_SOURCE_DIR}/README.md
          DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT development)
  return()
endif()
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE ${PROJECT_SOURCE_DIR}/README.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT runtime)
install(TARGETS imutrack RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
# What the executable reads at run time: the demo's recording, found by
# share_data_path() beside the executable (../share/imutrack/...).
install(FILES ${PROJECT_SOURCE_DIR}/recordings/xio_fusion/sensor_data.csv.gz
              ${PROJECT_SOURCE_DIR}/recordings/xio_fusion/LICENSE_MIT.md
        DESTINATION ${CMAKE_INSTALL_DATADIR}/imutrack/recordings/xio_fusion COMPONENT runtime)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/web/page/
        DESTINATION ${CMAKE_INSTALL_DATADIR}/imutrack/web/page COMPONENT runtime)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}
        COMPONENT runtime)
install(FILES ${PROJECT_SOURCE_DIR}/apps/imutrack/imutrack.example.toml
        DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples COMPONENT runtime)
install(FILES ${PROJECT_SOURCE_DIR}/apps/imutrack/imutrack.bash-completion
        DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME imutrack
        COMPONENT runtime)
# The systemd units, /etc/imutrack/imutrack.toml and the logrotate snippet: where they go depends
# on the prefix installed to, so a script decides at install time.
configure_file(${PROJECT_SOURCE_DIR}/cmake/install_service.cmake.in
               ${PROJECT_BINARY_DIR}/install_service.cmake @ONLY)
install(SCRIPT ${PROJECT_BINARY_DIR}/install_service.cmake COMPONENT runtime)
