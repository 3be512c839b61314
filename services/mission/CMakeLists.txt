add_executable(mission main.cpp)
target_link_libraries(mission PRIVATE mc_convert mc_steps mc_runtime)
