include(GoogleTest)

# Unit tests (one process).
add_executable(test_lcmtypes lcmtypes/test_roundtrip.cpp)
target_link_libraries(test_lcmtypes PRIVATE mc_lcmtypes GTest::gtest_main)
gtest_discover_tests(test_lcmtypes DISCOVERY_MODE PRE_TEST)

add_executable(test_runtime runtime/test_config.cpp runtime/test_service.cpp)
target_link_libraries(test_runtime PRIVATE mc_runtime GTest::gtest_main)
target_compile_definitions(test_runtime PRIVATE MC_CONFIG_DIR="${MC_CONFIG_DIR}")
gtest_discover_tests(test_runtime DISCOVERY_MODE PRE_TEST)

add_executable(test_model_file services/test_model_file.cpp)
target_link_libraries(test_model_file PRIVATE mc_model_file mc_model GTest::gtest_main)
target_include_directories(test_model_file PRIVATE support)
target_compile_definitions(test_model_file PRIVATE MC_CONFIG_DIR="${MC_CONFIG_DIR}")
gtest_discover_tests(test_model_file DISCOVERY_MODE PRE_TEST)

# Integration tests: real processes over real UDP multicast on loopback.
add_executable(lcm_peer support/lcm_peer.cpp)
target_link_libraries(lcm_peer PRIVATE mc_lcmtypes)

add_executable(test_monitor_udp integration/test_monitor_udp.cpp)
target_link_libraries(test_monitor_udp PRIVATE mc_lcmtypes GTest::gtest_main)
target_include_directories(test_monitor_udp PRIVATE support)
target_compile_definitions(test_monitor_udp PRIVATE MC_CHANNEL_MONITOR="$<TARGET_FILE:channel_monitor>")
add_dependencies(test_monitor_udp channel_monitor)
add_test(NAME udp.service_rejects_bad_messages COMMAND test_monitor_udp)

set(script_env
  MC_ROOT=${PROJECT_SOURCE_DIR} MC_BUILD_DIR=${PROJECT_BINARY_DIR}
  LCM_PEER=$<TARGET_FILE:lcm_peer> MC_TOOL=$<TARGET_FILE:mc_tool>
  MODEL_PUBLISHER=$<TARGET_FILE:model_publisher> BULLET_SIM=$<TARGET_FILE:bullet_sim>
  WHOLE_BODY_CTRL=$<TARGET_FILE:whole_body_ctrl>)
function(mc_script_test name script)
  add_test(NAME ${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${script_env}" ${ARGN})
endfunction()

mc_script_test(udp.every_type_between_processes integration/udp_types.sh TIMEOUT 60)
mc_script_test(udp.depth_images_30hz_no_loss integration/udp_depth.sh TIMEOUT 60)
mc_script_test(tools.logger_logplayer_replay integration/log_replay.sh TIMEOUT 120)
# mc up/down share the supervisor state directory: never run two at once.
mc_script_test(tools.process_manager integration/process_manager.sh TIMEOUT 120 RUN_SERIAL TRUE)
mc_script_test(tools.replay_check integration/replay_check.sh TIMEOUT 400 RUN_SERIAL TRUE)
mc_script_test(tools.cli_and_service_errors integration/cli_errors.sh TIMEOUT 60)
mc_script_test(tools.recorder_reports_a_full_disk integration/recorder.sh TIMEOUT 60)
mc_script_test(tools.echo_json_lines integration/echo.sh TIMEOUT 60)
mc_script_test(tools.plan_request_shows_progress integration/plan_progress.sh TIMEOUT 120)
mc_script_test(tools.spy_starts_with_types integration/spy.sh TIMEOUT 60)
mc_script_test(style.clang_format integration/style.sh TIMEOUT 60)
# The fuzz campaign: every service on one group, >= 2000 hostile messages per channel (all 14)
# and LCM fragments; no crash, no hang (scripts/fuzz.sh; `scripts/mc fuzz --minutes N` for long runs).
add_test(NAME fuzz.services_survive_hostile_messages
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh ${PROJECT_BINARY_DIR} --messages 2000 --port 7797 --seed 11)
set_tests_properties(fuzz.services_survive_hostile_messages PROPERTIES TIMEOUT 180 RUN_SERIAL TRUE)
add_test(NAME tools.bench_parser COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_bench_parser.py)
add_test(NAME tools.e2e_bench COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_e2e_bench.py)
add_test(NAME tools.replay_check_unanswered COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_replay_check.py)
set_tests_properties(tools.replay_check_unanswered PROPERTIES
  ENVIRONMENT "MC_ROOT=${PROJECT_SOURCE_DIR};MC_LCMTYPES_PY=${PROJECT_BINARY_DIR}/lcmtypes/python" TIMEOUT 60)
set_tests_properties(tools.e2e_bench PROPERTIES ENVIRONMENT "MC_ROOT=${PROJECT_SOURCE_DIR}" TIMEOUT 60)
set_tests_properties(tools.bench_parser PROPERTIES ENVIRONMENT "MC_ROOT=${PROJECT_SOURCE_DIR}" TIMEOUT 60)

# libmc
add_executable(test_libmc_model libmc/test_kinematics.cpp libmc/test_urdf_errors.cpp libmc/test_mesh_geometry.cpp libmc/test_force_distribution.cpp libmc/test_plausibility.cpp
  libmc/test_contact_sequence.cpp libmc/test_min_jerk.cpp libmc/test_min_jerk_through.cpp
  libmc/test_centred_wrenches.cpp)
target_link_libraries(test_libmc_model PRIVATE mc_model mc_force mc_plan mc_control GTest::gtest_main)
target_include_directories(test_libmc_model PRIVATE support)
target_compile_definitions(test_libmc_model PRIVATE MC_CONFIG_DIR="${MC_CONFIG_DIR}")
gtest_discover_tests(test_libmc_model DISCOVERY_MODE PRE_TEST)

# Reference solvers from Debian (tests and benchmarks only).
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET GLOBAL nlopt)
pkg_check_modules(CLP REQUIRED IMPORTED_TARGET GLOBAL clp)
add_library(mc_reference_qp STATIC support/reference_qp.cpp)
target_include_directories(mc_reference_qp PUBLIC support)
target_link_libraries(mc_reference_qp PUBLIC Eigen3::Eigen PRIVATE PkgConfig::NLOPT PkgConfig::CLP)

add_executable(test_libmc_qp libmc/test_qp.cpp)
target_link_libraries(test_libmc_qp PRIVATE mc_qp mc_reference_qp GTest::gtest_main)
gtest_discover_tests(test_libmc_qp DISCOVERY_MODE PRE_TEST)

pkg_check_modules(KDL REQUIRED IMPORTED_TARGET GLOBAL orocos-kdl)
add_library(mc_kdl_tree STATIC support/kdl_tree.cpp)
target_include_directories(mc_kdl_tree PUBLIC support)
target_link_libraries(mc_kdl_tree PUBLIC PkgConfig::KDL PRIVATE urdfdom::urdfdom_model)

add_executable(test_libmc_fk_references libmc/test_fk_references.cpp)
target_link_libraries(test_libmc_fk_references PRIVATE mc_model mc_bullet_model mc_kdl_tree GTest::gtest_main)
target_compile_definitions(test_libmc_fk_references PRIVATE MC_CONFIG_DIR="${MC_CONFIG_DIR}")
gtest_discover_tests(test_libmc_fk_references DISCOVERY_MODE PRE_TEST)

if(MC_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# Simulation
add_executable(test_sim sim/test_sim_world.cpp sim/test_scene.cpp sim/test_sim_meshes.cpp)
target_link_libraries(test_sim PRIVATE mc_sim mc_force GTest::gtest_main)
target_compile_definitions(test_sim PRIVATE MC_CONFIG_DIR="${MC_CONFIG_DIR}" MC_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
target_include_directories(test_sim PRIVATE libmc support)
gtest_discover_tests(test_sim DISCOVERY_MODE PRE_TEST)

add_executable(test_bullet_sim_udp integration/test_bullet_sim_udp.cpp)
target_link_libraries(test_bullet_sim_udp PRIVATE mc_lcmtypes GTest::gtest_main)
target_include_directories(test_bullet_sim_udp PRIVATE support)
target_compile_definitions(test_bullet_sim_udp PRIVATE MC_BULLET_SIM="$<TARGET_FILE:bullet_sim>" MC_CONFIG_DIR="${MC_CONFIG_DIR}")
add_dependencies(test_bullet_sim_udp bullet_sim)
gtest_discover_tests(test_bullet_sim_udp DISCOVERY_MODE PRE_TEST TEST_PREFIX udp.)

add_executable(test_libmc_stance libmc/test_stance.cpp)
target_link_libraries(test_libmc_stance PRIVATE mc_stance mc_plan mc_sim GTest::gtest_main)
target_include_directories(test_libmc_stance PRIVATE libmc support)
target_compile_definitions(test_libmc_stance PRIVATE MC_CONFIG_DIR="${MC_CONFIG_DIR}")
target_compile_definitions(test_libmc_stance PRIVATE MC_CONFIG_DIR="${MC_CONFIG_DIR}")
gtest_discover_tests(test_libmc_stance DISCOVERY_MODE PRE_TEST)

add_executable(test_libmc_collision libmc/test_collision.cpp libmc/test_support_solid.cpp libmc/test_mesh_collision.cpp)
target_link_libraries(test_libmc_collision PRIVATE mc_collision GTest::gtest_main)
target_include_directories(test_libmc_collision PRIVATE support)
target_compile_definitions(test_libmc_collision PRIVATE MC_CONFIG_DIR="${MC_CONFIG_DIR}")
gtest_discover_tests(test_libmc_collision DISCOVERY_MODE PRE_TEST)

add_executable(test_libmc_cbirrt libmc/test_cbirrt.cpp)
target_link_libraries(test_libmc_cbirrt PRIVATE mc_plan mc_cbirrt mc_stance mc_sim GTest::gtest_main)
target_include_directories(test_libmc_cbirrt PRIVATE libmc support)
target_compile_definitions(test_libmc_cbirrt PRIVATE MC_CONFIG_DIR="${MC_CONFIG_DIR}")
gtest_discover_tests(test_libmc_cbirrt DISCOVERY_MODE PRE_TEST)

add_executable(test_libmc_sequence libmc/test_sequence_planner.cpp)
target_link_libraries(test_libmc_sequence PRIVATE mc_plan mc_sim GTest::gtest_main)
target_include_directories(test_libmc_sequence PRIVATE libmc support)
target_compile_definitions(test_libmc_sequence PRIVATE MC_CONFIG_DIR="${MC_CONFIG_DIR}")
gtest_discover_tests(test_libmc_sequence DISCOVERY_MODE PRE_TEST)

add_library(mc_plan_validator STATIC support/plan_validator.cpp)
target_include_directories(mc_plan_validator PUBLIC support)
target_link_libraries(mc_plan_validator PUBLIC mc_plan)
target_link_libraries(test_libmc_sequence PRIVATE mc_plan_validator)

add_executable(test_libmc_families libmc/test_terrain_problem.cpp)
target_link_libraries(test_libmc_families PRIVATE mc_families mc_sim mc_plan_validator GTest::gtest_main)
target_include_directories(test_libmc_families PRIVATE libmc support)
target_compile_definitions(test_libmc_families PRIVATE MC_CONFIG_DIR="${MC_CONFIG_DIR}")
gtest_discover_tests(test_libmc_families DISCOVERY_MODE PRE_TEST)

add_executable(test_contact_planner_udp integration/test_contact_planner_udp.cpp)
target_link_libraries(test_contact_planner_udp PRIVATE mc_convert mc_plan_validator GTest::gtest_main)
target_include_directories(test_contact_planner_udp PRIVATE support)
target_compile_definitions(test_contact_planner_udp PRIVATE MC_CONFIG_DIR="${MC_CONFIG_DIR}"
  MC_CONTACT_PLANNER="$<TARGET_FILE:contact_planner>" MC_MODEL_PUBLISHER="$<TARGET_FILE:model_publisher>"
  MC_BULLET_SIM="$<TARGET_FILE:bullet_sim>")
add_dependencies(test_contact_planner_udp contact_planner model_publisher bullet_sim)
gtest_discover_tests(test_contact_planner_udp DISCOVERY_MODE PRE_TEST TEST_PREFIX udp. PROPERTIES TIMEOUT 300)

add_executable(test_contact_report services/test_contact_report.cpp services/test_map_report.cpp)
target_link_libraries(test_contact_report PRIVATE mc_contact_report GTest::gtest_main)
target_compile_definitions(test_contact_report PRIVATE MC_CONFIG_DIR="${MC_CONFIG_DIR}")
gtest_discover_tests(test_contact_report DISCOVERY_MODE PRE_TEST)

add_executable(test_task_file services/test_task_file.cpp)
target_link_libraries(test_task_file PRIVATE mc_contact_planner_task GTest::gtest_main)
target_compile_definitions(test_task_file PRIVATE MC_CONFIG_DIR="${MC_CONFIG_DIR}")
gtest_discover_tests(test_task_file DISCOVERY_MODE PRE_TEST)
add_executable(test_plan_task services/test_plan_task.cpp)
target_link_libraries(test_plan_task PRIVATE mc_contact_planner_task mc_model GTest::gtest_main)
target_compile_definitions(test_plan_task PRIVATE MC_CONFIG_DIR="${MC_CONFIG_DIR}")
target_include_directories(test_plan_task PRIVATE support)
gtest_discover_tests(test_plan_task DISCOVERY_MODE PRE_TEST)

# Control: the balancing controller around the simulation, in one process.
add_executable(test_control control/test_balance_closed_loop.cpp control/test_supervisor.cpp)
target_link_libraries(test_control PRIVATE mc_control mc_sim GTest::gtest_main)
target_include_directories(test_control PRIVATE support)
target_include_directories(test_control PRIVATE control)
target_compile_definitions(test_control PRIVATE MC_CONFIG_DIR="${MC_CONFIG_DIR}")
gtest_discover_tests(test_control DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 300)

# Control over a lossy link between two network namespaces (root, nftables; netns_loss.sh).
add_executable(test_loss_netns integration/test_loss_netns.cpp)
target_link_libraries(test_loss_netns PRIVATE mc_lcmtypes GTest::gtest_main)
target_include_directories(test_loss_netns PRIVATE support)
target_compile_definitions(test_loss_netns PRIVATE MC_CONFIG_DIR="${MC_CONFIG_DIR}"
  MC_WHOLE_BODY_CTRL="$<TARGET_FILE:whole_body_ctrl>" MC_MODEL_PUBLISHER="$<TARGET_FILE:model_publisher>"
  MC_BULLET_SIM="$<TARGET_FILE:bullet_sim>" MC_CONTACT_PLANNER="$<TARGET_FILE:contact_planner>")
add_dependencies(test_loss_netns whole_body_ctrl model_publisher bullet_sim contact_planner)
# 10 % of the packets lost each way: the robot balances and absorbs a push. The bench measures
# the largest loss it survives, and the largest at which the paper's climb completes
# (loss_survived.sh). The climb (about 3.5 minutes in real time) is not in the suite: over 10-20 %
# loss it completed in 5 of 7 runs; one fell at 125 s of a 141 s plan after its force residual
# stayed beyond the bound (80 N) for a second, one held at 53 s (8 N for a second). Run it with
#   sudo MC_LOSS_PERCENT=10 ... netns_loss.sh LossNetns.ClimbsThePaperStairsOverALossyLink
foreach(what BalancesAndAbsorbsAPushOverALossyLink)
  add_test(NAME netns.LossNetns.${what} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/netns_loss.sh LossNetns.${what})
  set_tests_properties(netns.LossNetns.${what} PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE
    ENVIRONMENT "${script_env};MC_TEST_LOSS_NETNS=$<TARGET_FILE:test_loss_netns>;MC_LOSS_PERCENT=10")
endforeach()

# Its own binary: it replaces the C allocator to count the controller tick's allocations.
add_executable(test_tick_allocations control/test_tick_allocations.cpp)
target_link_libraries(test_tick_allocations PRIVATE mc_control mc_plan mc_sim GTest::gtest_main)
target_include_directories(test_tick_allocations PRIVATE support control)
target_compile_definitions(test_tick_allocations PRIVATE MC_CONFIG_DIR="${MC_CONFIG_DIR}")
gtest_discover_tests(test_tick_allocations DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 300)

add_executable(test_whole_body_ctrl_udp integration/test_whole_body_ctrl_udp.cpp)
target_link_libraries(test_whole_body_ctrl_udp PRIVATE mc_lcmtypes GTest::gtest_main)
target_include_directories(test_whole_body_ctrl_udp PRIVATE support)
target_compile_definitions(test_whole_body_ctrl_udp PRIVATE MC_CONFIG_DIR="${MC_CONFIG_DIR}"
  MC_WHOLE_BODY_CTRL="$<TARGET_FILE:whole_body_ctrl>" MC_MODEL_PUBLISHER="$<TARGET_FILE:model_publisher>"
  MC_BULLET_SIM="$<TARGET_FILE:bullet_sim>")
add_dependencies(test_whole_body_ctrl_udp whole_body_ctrl model_publisher bullet_sim)
gtest_discover_tests(test_whole_body_ctrl_udp DISCOVERY_MODE PRE_TEST TEST_PREFIX udp. TEST_FILTER "*-*Loaded*"
  PROPERTIES TIMEOUT 300)
gtest_discover_tests(test_whole_body_ctrl_udp DISCOVERY_MODE PRE_TEST TEST_PREFIX udp. TEST_FILTER "*Loaded*"
  PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)

# A plan followed in real time with the machine loaded: paused on late states, resumed.
add_executable(test_plan_under_load_udp integration/test_plan_under_load_udp.cpp)
target_link_libraries(test_plan_under_load_udp PRIVATE mc_convert mc_sim GTest::gtest_main)
target_include_directories(test_plan_under_load_udp PRIVATE support)
target_compile_definitions(test_plan_under_load_udp PRIVATE MC_CONFIG_DIR="${MC_CONFIG_DIR}"
  MC_WHOLE_BODY_CTRL="$<TARGET_FILE:whole_body_ctrl>" MC_MODEL_PUBLISHER="$<TARGET_FILE:model_publisher>"
  MC_BULLET_SIM="$<TARGET_FILE:bullet_sim>")
add_dependencies(test_plan_under_load_udp whole_body_ctrl model_publisher bullet_sim)
gtest_discover_tests(test_plan_under_load_udp DISCOVERY_MODE PRE_TEST TEST_PREFIX udp.
  PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)

add_executable(test_stairs_climb_udp integration/test_stairs_climb_udp.cpp)
target_link_libraries(test_stairs_climb_udp PRIVATE mc_convert GTest::gtest_main)
target_include_directories(test_stairs_climb_udp PRIVATE support)
target_compile_definitions(test_stairs_climb_udp PRIVATE MC_CONFIG_DIR="${MC_CONFIG_DIR}"
  MC_WHOLE_BODY_CTRL="$<TARGET_FILE:whole_body_ctrl>" MC_MODEL_PUBLISHER="$<TARGET_FILE:model_publisher>"
  MC_BULLET_SIM="$<TARGET_FILE:bullet_sim>" MC_CONTACT_PLANNER="$<TARGET_FILE:contact_planner>")
add_dependencies(test_stairs_climb_udp whole_body_ctrl model_publisher bullet_sim contact_planner)
gtest_discover_tests(test_stairs_climb_udp DISCOVERY_MODE PRE_TEST TEST_PREFIX udp. PROPERTIES TIMEOUT 600)

# Perception (Sec. II)
add_library(mc_perception_scene STATIC support/perception_scene.cpp support/perception_truth.cpp support/perception_eval.cpp)
target_include_directories(mc_perception_scene PUBLIC support)
target_link_libraries(mc_perception_scene PUBLIC mc_perception mc_sim)
# PCL's organized plane extraction: the perception benchmark's baseline (PCL stays in its .cpp).
find_package(PCL 1.13 REQUIRED COMPONENTS common features segmentation)
add_library(mc_pcl_plane_baseline STATIC support/pcl_plane_baseline.cpp)
target_include_directories(mc_pcl_plane_baseline PUBLIC support)
target_link_libraries(mc_pcl_plane_baseline PUBLIC mc_perception Eigen3::Eigen PRIVATE pcl_common pcl_features pcl_segmentation)
add_executable(test_perception perception/test_depth_rendering.cpp perception/test_segmentation_stages.cpp
  perception/test_perception_scenes.cpp perception/test_surface_map.cpp perception/test_obstacle_grid.cpp
  perception/test_self_filter.cpp perception/test_body_free_space.cpp)
target_link_libraries(test_perception PRIVATE mc_perception_scene GTest::gtest_main)
target_compile_definitions(test_perception PRIVATE MC_CONFIG_DIR="${MC_CONFIG_DIR}")
gtest_discover_tests(test_perception DISCOVERY_MODE PRE_TEST)
add_executable(test_convert_perception convert/test_perception_messages.cpp)
target_link_libraries(test_convert_perception PRIVATE mc_convert GTest::gtest_main)
gtest_discover_tests(test_convert_perception DISCOVERY_MODE PRE_TEST)
add_executable(test_perception_udp integration/test_perception_udp.cpp)
target_link_libraries(test_perception_udp PRIVATE mc_convert GTest::gtest_main)
target_include_directories(test_perception_udp PRIVATE support)
target_compile_definitions(test_perception_udp PRIVATE MC_CONFIG_DIR="${MC_CONFIG_DIR}"
  MC_BULLET_SIM="$<TARGET_FILE:bullet_sim>" MC_CAMERA_SIM="$<TARGET_FILE:camera_sim>"
  MC_SURFACE_MAPPER="$<TARGET_FILE:surface_mapper>" MC_MODEL_PUBLISHER="$<TARGET_FILE:model_publisher>"
  MC_BUILD_DIR="${PROJECT_BINARY_DIR}" MC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_perception_udp bullet_sim camera_sim surface_mapper model_publisher mc_calibrate_depth)
gtest_discover_tests(test_perception_udp DISCOVERY_MODE PRE_TEST TEST_PREFIX udp. PROPERTIES TIMEOUT 120)
add_executable(test_pcl_baseline perception/test_pcl_baseline.cpp)
target_link_libraries(test_pcl_baseline PRIVATE mc_perception_scene mc_pcl_plane_baseline GTest::gtest_main)
target_compile_definitions(test_pcl_baseline PRIVATE MC_CONFIG_DIR="${MC_CONFIG_DIR}")
gtest_discover_tests(test_pcl_baseline DISCOVERY_MODE PRE_TEST)

# Footstep planning (Sec. III)
add_executable(test_steps steps/test_footstep_search.cpp steps/test_capability_map.cpp steps/test_support_index.cpp
  steps/test_subgoal.cpp)
target_link_libraries(test_steps PRIVATE mc_steps GTest::gtest_main)
target_compile_definitions(test_steps PRIVATE MC_CONFIG_DIR="${MC_CONFIG_DIR}")
target_include_directories(test_steps PRIVATE support)
gtest_discover_tests(test_steps DISCOVERY_MODE PRE_TEST)
add_executable(test_step_planner_udp integration/test_step_planner_udp.cpp)
target_link_libraries(test_step_planner_udp PRIVATE mc_lcmtypes mc_convert mc_steps mc_model_file mc_capability_config GTest::gtest_main)
target_include_directories(test_step_planner_udp PRIVATE support)
target_compile_definitions(test_step_planner_udp PRIVATE MC_CONFIG_DIR="${MC_CONFIG_DIR}"
  MC_BULLET_SIM="$<TARGET_FILE:bullet_sim>" MC_STEP_PLANNER="$<TARGET_FILE:step_planner>"
  MC_MODEL_PUBLISHER="$<TARGET_FILE:model_publisher>" MC_CONTACT_PLANNER="$<TARGET_FILE:contact_planner>")
add_dependencies(test_step_planner_udp bullet_sim step_planner model_publisher contact_planner)
gtest_discover_tests(test_step_planner_udp DISCOVERY_MODE PRE_TEST TEST_PREFIX udp. PROPERTIES TIMEOUT 120)

# Fig. 1 end to end: eight processes over UDP in lockstep on a short course.
add_executable(test_e2e_udp integration/test_e2e_udp.cpp)
target_link_libraries(test_e2e_udp PRIVATE mc_lcmtypes mc_convert mc_steps mc_model_file mc_capability_config GTest::gtest_main)
target_include_directories(test_e2e_udp PRIVATE support)
target_compile_definitions(test_e2e_udp PRIVATE MC_CONFIG_DIR="${MC_CONFIG_DIR}"
  MC_BULLET_SIM="$<TARGET_FILE:bullet_sim>" MC_STEP_PLANNER="$<TARGET_FILE:step_planner>"
  MC_MODEL_PUBLISHER="$<TARGET_FILE:model_publisher>" MC_CONTACT_PLANNER="$<TARGET_FILE:contact_planner>"
  MC_CAMERA_SIM="$<TARGET_FILE:camera_sim>" MC_SURFACE_MAPPER="$<TARGET_FILE:surface_mapper>"
  MC_WHOLE_BODY_CTRL="$<TARGET_FILE:whole_body_ctrl>" MC_MISSION="$<TARGET_FILE:mission>"
  MC_BUILD_DIR="${PROJECT_BINARY_DIR}" MC_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/mc")
add_dependencies(test_e2e_udp bullet_sim step_planner model_publisher contact_planner camera_sim surface_mapper
  whole_body_ctrl mission mc_replay_feed)
gtest_discover_tests(test_e2e_udp DISCOVERY_MODE PRE_TEST TEST_PREFIX udp. PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
# The viewer in Debian's headless Chromium, driven by puppeteer-core (services/viewer/web/node_modules).
find_package(nlohmann_json 3.10 REQUIRED)
add_executable(test_viewer_udp integration/test_viewer_udp.cpp)
target_link_libraries(test_viewer_udp PRIVATE mc_lcmtypes mc_model mc_sim nlohmann_json::nlohmann_json GTest::gtest_main)
target_include_directories(test_viewer_udp PRIVATE support ${PROJECT_SOURCE_DIR}/sim/bullet_sim)
target_compile_definitions(test_viewer_udp PRIVATE MC_CONFIG_DIR="${MC_CONFIG_DIR}" MC_BUILD_DIR="${PROJECT_BINARY_DIR}"
  MC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MC_VIEWER="$<TARGET_FILE:viewer>" MC_MODEL_PUBLISHER="$<TARGET_FILE:model_publisher>")
add_dependencies(test_viewer_udp viewer model_publisher)
gtest_discover_tests(test_viewer_udp DISCOVERY_MODE PRE_TEST TEST_PREFIX udp. PROPERTIES TIMEOUT 240 RUN_SERIAL TRUE)
