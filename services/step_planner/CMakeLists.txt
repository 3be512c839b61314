# The capability map's options from the robot's YAML: mc_capability_map and step_planner.
add_library(mc_capability_config capability_config.cpp)
target_include_directories(mc_capability_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mc_capability_config PUBLIC mc_steps PRIVATE mc_runtime)

add_executable(step_planner main.cpp)
target_link_libraries(step_planner PRIVATE mc_convert mc_steps mc_runtime mc_capability_config)
