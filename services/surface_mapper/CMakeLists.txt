add_executable(surface_mapper main.cpp)
target_link_libraries(surface_mapper PRIVATE mc_convert mc_perception mc_runtime Threads::Threads)
