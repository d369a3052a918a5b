strata_add_core(icp_odometry SOURCES icp_odometry.cpp options.cpp tracking_params.cpp
                cicp_params.cpp
                LIBRARIES mrpt::slam mrpt::maps mrpt::obs strata::framework)
strata_add_plugin(icp_odometry SOURCES plugin.cpp LIBRARIES strata_icp_odometry_core)
