# occupancy_grid_2d: MRPT occupancy grid from 2D range scans, re-rendered from revised poses;
# written as .gridmap.gz, PNG with legend and ROS map_server PGM + YAML (strata::grid's
# writers). The core knows nothing of plugins; plugin.cpp is the glue.
strata_add_core(occupancy_grid_2d
  SOURCES grid_builder.cpp
  LIBRARIES mrpt::maps mrpt::obs strata::framework)

strata_add_plugin(occupancy_grid_2d SOURCES plugin.cpp
  LIBRARIES strata_occupancy_grid_2d_core strata::grid)
