# textured_model_compare: the indoor paper's Figs. 9-10 comparison on simulated data, the
# simulator's view from a pose next to the model's render with the mean absolute pixel difference
# (plugins/textured_model/README.md). A tool, not a plugin: it links textured_model's core and the
# simulator's (for the true world), which no plugin may.
if(NOT TARGET strata_textured_model_core OR NOT TARGET strata_sim_world_core)
  return()
endif()
add_executable(textured_model_compare textured_model_compare.cpp)
target_link_libraries(textured_model_compare PRIVATE strata_textured_model_core
                      strata_sim_world_core)
