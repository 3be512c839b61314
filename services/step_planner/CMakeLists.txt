add_executable(step_planner main.cpp)
target_link_libraries(step_planner PRIVATE mc_convert mc_steps mc_runtime)
