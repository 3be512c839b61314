add_executable(camera_sim main.cpp)
target_link_libraries(camera_sim PRIVATE mc_convert mc_perception mc_runtime Threads::Threads)
