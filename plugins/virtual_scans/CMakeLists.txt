# virtual_scans: the urban paper's 3D perception (Sec. II) as a virtual sensor. The algorithm
# cores (one purpose per file, plain C++ on RangeImage) form a static library linked by the
# plugin, the tests and the benchmark; plugin.cpp is the glue.
strata_add_core(virtual_scans
  SOURCES edge_detection.cpp segmentation.cpp object_classification.cpp landmark_scan.cpp
          landmark_filter.cpp obstacle_scan.cpp perception.cpp scan_adapter.cpp scan_output.cpp
          debug_images.cpp row_alignment.cpp
          surface_check.cpp sensor_params.cpp
  LIBRARIES strata::framework mrpt::maps mrpt::obs mrpt::poses mrpt::img)

strata_add_plugin(virtual_scans SOURCES plugin.cpp LIBRARIES strata_virtual_scans_core)
