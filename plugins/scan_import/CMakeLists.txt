# scan_import: real 3D scans as frames. `uos_source` reads 3DTK's uos folders (Hannover
# campus scans of the urban paper), `pointcloud_source` reads xyz text / OctoMap scan graphs,
# PCD and PLY. The core knows nothing of plugins; plugin.cpp is the glue. See docs/scan-import.md.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

strata_add_core(scan_import
  SOURCES input_stream.cpp text_parse.cpp frame_conversion.cpp return_filter.cpp
          range_image.cpp profile_grid.cpp profile_detection.cpp scanner_model.cpp
          scanner_centre.cpp angular_grid.cpp organise.cpp observations.cpp
          uos_format.cpp uos_sequence.cpp xyz_format.cpp lzf.cpp pcd_format.cpp ply_format.cpp
          cloud_files.cpp cloud_sequence.cpp preview.cpp
  LIBRARIES strata::framework mrpt::maps mrpt::obs mrpt::poses mrpt::img
            opencv_core opencv_imgproc opencv_imgcodecs)
target_include_directories(strata_scan_import_core PRIVATE ${OpenCV_INCLUDE_DIRS})

strata_add_plugin(scan_import SOURCES plugin.cpp source_params.cpp LIBRARIES strata_scan_import_core)
