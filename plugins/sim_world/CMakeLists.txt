# sim_world: simulated worlds with ground truth and the sensors of the two reference papers.
# The algorithm core (plain C++ over MRPT types) is a static library linked by the plugin, the
# render tool, the tests and the benchmark.
strata_add_core(sim_world
  SOURCES classes.cpp random.cpp primitives.cpp texture.cpp world.cpp world_builders.cpp
          world_parser.cpp bvh.cpp scene.cpp route.cpp lrf.cpp rotating_laser.cpp
          omnistereo.cpp odometry.cpp ray_labels.cpp occupancy.cpp
          robot_simulator.cpp render.cpp
  LIBRARIES strata::framework mrpt::maps mrpt::obs mrpt::poses mrpt::img)

strata_add_plugin(sim_world SOURCES plugin.cpp sim_params.cpp LIBRARIES strata_sim_world_core)

# Pictures of a world and of one observation of each sensor, for a person to check by eye.
add_executable(sim_world_render render_tool.cpp)
target_link_libraries(sim_world_render PRIVATE strata_sim_world_core)
strata_target_warnings(sim_world_render)
