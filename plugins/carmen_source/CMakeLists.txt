strata_add_core(carmen_source
  SOURCES carmen_reader.cpp carmen_frames.cpp
  LIBRARIES strata::framework mrpt::obs)

strata_add_plugin(carmen_source SOURCES plugin.cpp LIBRARIES strata_carmen_source_core)
