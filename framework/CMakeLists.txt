# libstrata: the SDK every plugin links (public headers in include/strata) and the host.
find_package(ZLIB REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(BZip2 REQUIRED)
find_package(nlohmann_json REQUIRED)
file(GLOB strata_framework_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(strata_framework SHARED ${strata_framework_sources})
add_library(strata::framework ALIAS strata_framework)
set_target_properties(strata_framework PROPERTIES
  OUTPUT_NAME strata
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  EXPORT_NAME framework)
target_include_directories(strata_framework
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(strata_framework
  PUBLIC mrpt::obs mrpt::poses mrpt::config mrpt::system mrpt::io mrpt::serialization
  PRIVATE ${CMAKE_DL_LIBS} ZLIB::ZLIB BZip2::BZip2 nlohmann_json::nlohmann_json)
strata_target_warnings(strata_framework PEDANTIC)
target_compile_definitions(strata_framework PRIVATE
  STRATA_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_PREFIX}/${STRATA_INSTALL_PLUGIN_DIR}")

# Scan registration for `strata relations` (reference relations of a run): a static library of
# the command alone, so libstrata's SDK stays free of mrpt::maps (CObservationPointCloud lives
# there) and nanoflann. Its tests link it too.
file(GLOB strata_registration_sources CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/registration/*.cpp)
add_library(strata_registration STATIC ${strata_registration_sources})
target_include_directories(strata_registration PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(strata_registration PUBLIC strata::framework mrpt::maps Eigen3::Eigen)
strata_target_warnings(strata_registration PEDANTIC)

# The `strata` command.
file(GLOB strata_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(strata ${strata_cli_sources})
target_link_libraries(strata PRIVATE strata::framework strata_registration
  nlohmann_json::nlohmann_json)
target_include_directories(strata PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
strata_target_warnings(strata PEDANTIC)
set_target_properties(strata PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

# SDK components (installed; find_package(strata COMPONENTS <name>)).
add_subdirectory(rosmsg)
add_subdirectory(grid)

# Installed SDK: headers, library, command and the CMake package `find_package(strata)`.
include(CMakePackageConfigHelpers)
install(TARGETS strata_framework EXPORT strataTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS strata RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/strata DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT strataTargets NAMESPACE strata:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/strata)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/strataConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/strataConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/strata
  PATH_VARS STRATA_INSTALL_PLUGIN_DIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/strataConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/strataConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/strataConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/cmake/StrataPlugin.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/strata)
