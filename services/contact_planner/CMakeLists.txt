add_library(mc_contact_planner_task task_file.cpp plan_task.cpp map_terrain.cpp)
target_include_directories(mc_contact_planner_task PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mc_contact_planner_task PUBLIC mc_convert PRIVATE yaml-cpp)

add_executable(contact_planner main.cpp)
target_link_libraries(contact_planner PRIVATE mc_contact_planner_task mc_runtime Threads::Threads)
