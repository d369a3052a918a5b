# Unit tests: matchers, solver and the plugin on a simulated ring corridor (no data, no .so).
strata_add_test(test_network_slam
  SOURCES test_network_slam.cpp ${PROJECT_SOURCE_DIR}/plugins/network_slam/plugin.cpp
  LIBRARIES strata_network_slam_core strata::framework
  LABELS unit
  SYSTEM_CASES NetworkSlamPlugin.WithoutLoopClosureTheRingDrifts
               NetworkSlamPlugin.LoopClosureOnASimulatedRingBeatsOdometryByFar
               NetworkSlamPlugin.MrptGraphSlamSolverClosesTheRingToo)

# On ../shared/datasets/radish/aces.clf.bz2 + aces.relations (skipped when absent); needs the
# CARMEN reader of plugins/carmen_source. The whole log (7,374 scans, about a minute) with a CPU
# time goal: a system test (Release build only).
if(TARGET strata_carmen_source_core)
  strata_add_test(test_network_slam_aces
    SOURCES test_network_slam_aces.cpp ${PROJECT_SOURCE_DIR}/plugins/network_slam/plugin.cpp
    LIBRARIES strata_network_slam_core strata_carmen_source_core strata::framework
    LABELS system)
endif()

# The wide-basin loop closure (correlative search, ridge closures) on the simulated ring.
strata_add_test(test_network_slam_wide
  SOURCES test_network_slam_wide.cpp ${PROJECT_SOURCE_DIR}/plugins/network_slam/plugin.cpp
  LIBRARIES strata_network_slam_core strata::framework
  LABELS unit
  SYSTEM_CASES NetworkSlamPlugin.WideSearchClosesALoopTheLocalMatcherMisses
               NetworkSlamPlugin.WideSearchClosesNoFalseLoopInARepeatingCorridor)
