add_executable(mc_tool mc_tool.cpp)
target_link_libraries(mc_tool PRIVATE mc_lcmtypes)

add_library(mc_contact_report contact_report.cpp map_report.cpp)
target_include_directories(mc_contact_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mc_contact_report PUBLIC mc_convert)

add_executable(mc_report mc_report.cpp)
target_link_libraries(mc_report PRIVATE mc_contact_report)

add_executable(mc_fuzz mc_fuzz.cpp)
target_link_libraries(mc_fuzz PRIVATE mc_lcmtypes)

add_executable(mc_calibrate_depth mc_calibrate_depth.cpp)
target_link_libraries(mc_calibrate_depth PRIVATE mc_convert mc_perception)

add_executable(mc_capability_map mc_capability_map.cpp)
target_link_libraries(mc_capability_map PRIVATE mc_steps mc_model_file mc_capability_config)

add_library(mc_log_merge log_merge.cpp)
target_include_directories(mc_log_merge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mc_log_merge PUBLIC PkgConfig::LCM)

add_executable(mc_recorder mc_recorder.cpp)
target_link_libraries(mc_recorder PRIVATE mc_runtime mc_log_merge)

add_executable(mc_replay_feed mc_replay_feed.cpp)
target_link_libraries(mc_replay_feed PRIVATE mc_lcmtypes)
