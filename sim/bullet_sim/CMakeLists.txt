# The simulated world (no LCM) and the bullet_sim service around it.
add_library(mc_sim contact_iterations.cpp contact_rows.cpp contact_solver.cpp scene.cpp sim_world.cpp)
target_include_directories(mc_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mc_sim PUBLIC mc_bullet_model PRIVATE yaml-cpp)

add_executable(bullet_sim main.cpp)
target_link_libraries(bullet_sim PRIVATE mc_sim mc_runtime)
