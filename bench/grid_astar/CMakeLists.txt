# grid_astar benchmark: inflation and A* on 1000 x 1000 grids against textbook anchors.
add_executable(bench_grid_astar bench_grid_astar.cpp)
target_link_libraries(bench_grid_astar PRIVATE strata_grid_astar_core)
