# strata::rosmsg: the ROS message vocabulary without ROS (SDK component, installed): message
# structs, the ROS 1 and CDR wire formats, the conversions to and from MRPT observations, the
# transform tree, and the recording source and writer cores shared by the bag and MCAP plugins
# (and the live ROS plugins). Consumers: find_package(strata COMPONENTS rosmsg).
find_package(BZip2 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STRATA_LZ4 REQUIRED IMPORTED_TARGET liblz4)
pkg_check_modules(STRATA_ZSTD REQUIRED IMPORTED_TARGET libzstd)
file(GLOB strata_rosmsg_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(strata_rosmsg SHARED ${strata_rosmsg_sources})
add_library(strata::rosmsg ALIAS strata_rosmsg)
set_target_properties(strata_rosmsg PROPERTIES
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  EXPORT_NAME rosmsg)
target_include_directories(strata_rosmsg
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(strata_rosmsg PUBLIC strata::framework mrpt::maps mrpt::obs mrpt::poses
  PRIVATE BZip2::BZip2 PkgConfig::STRATA_LZ4 PkgConfig::STRATA_ZSTD)
strata_target_warnings(strata_rosmsg PEDANTIC)

install(TARGETS strata_rosmsg EXPORT strataTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/strata DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
