# Benchmarks: `scripts/mc bench` runs every entry of build/bench/manifest.txt and prints
# BENCH lines (scripts/lib/bench.py). Kinds: gbench = a Google Benchmark executable,
# lines = a command that prints BENCH lines itself.
set_property(GLOBAL PROPERTY MC_BENCH_MANIFEST "")
function(mc_benchmark kind)
  list(JOIN ARGN " " command)
  set_property(GLOBAL APPEND PROPERTY MC_BENCH_MANIFEST "${kind}\t${command}")
endfunction()

add_executable(bench_lcm_codec bench_lcm_codec.cpp)
target_link_libraries(bench_lcm_codec PRIVATE mc_lcmtypes benchmark::benchmark)
mc_benchmark(gbench $<TARGET_FILE:bench_lcm_codec>)
mc_benchmark(lines env LCM_PEER=$<TARGET_FILE:lcm_peer> bash ${CMAKE_CURRENT_SOURCE_DIR}/udp_depth_latency.sh)

# DART 6.12 (libdart-dev, libdart-utils-urdf-dev): the kinematics peer with its own CoM Jacobian
find_package(DART 6.12 REQUIRED COMPONENTS utils-urdf CONFIG)
add_executable(bench_kinematics bench_kinematics.cpp)
target_link_libraries(bench_kinematics PRIVATE mc_model mc_kdl_tree dart dart-utils-urdf benchmark::benchmark)
target_compile_definitions(bench_kinematics PRIVATE MC_CONFIG_DIR="${MC_CONFIG_DIR}")
mc_benchmark(gbench $<TARGET_FILE:bench_kinematics>)

add_executable(bench_force_qp bench_force_qp.cpp)
target_link_libraries(bench_force_qp PRIVATE mc_force mc_reference_qp benchmark::benchmark)
target_compile_definitions(bench_force_qp PRIVATE MC_CONFIG_DIR="${MC_CONFIG_DIR}")
mc_benchmark(gbench $<TARGET_FILE:bench_force_qp>)

add_executable(bench_sim bench_sim.cpp)
target_link_libraries(bench_sim PRIVATE mc_sim mc_force)
target_compile_definitions(bench_sim PRIVATE MC_CONFIG_DIR="${MC_CONFIG_DIR}")
mc_benchmark(lines $<TARGET_FILE:bench_sim>)

add_executable(bench_stance bench_stance.cpp)
target_link_libraries(bench_stance PRIVATE mc_stance mc_sim)
target_compile_definitions(bench_stance PRIVATE MC_CONFIG_DIR="${MC_CONFIG_DIR}")
mc_benchmark(lines $<TARGET_FILE:bench_stance>)

add_executable(bench_cbirrt bench_cbirrt.cpp)
target_link_libraries(bench_cbirrt PRIVATE mc_plan mc_cbirrt mc_stance mc_sim)
target_include_directories(bench_cbirrt PRIVATE ${PROJECT_SOURCE_DIR}/test/support ${PROJECT_SOURCE_DIR}/test/libmc)
target_compile_definitions(bench_cbirrt PRIVATE MC_CONFIG_DIR="${MC_CONFIG_DIR}")
mc_benchmark(lines $<TARGET_FILE:bench_cbirrt>)

add_executable(bench_plan bench_plan.cpp)
target_link_libraries(bench_plan PRIVATE mc_plan mc_control mc_sim)
target_include_directories(bench_plan PRIVATE ${PROJECT_SOURCE_DIR}/test/support ${PROJECT_SOURCE_DIR}/test/libmc)
target_compile_definitions(bench_plan PRIVATE MC_CONFIG_DIR="${MC_CONFIG_DIR}")
mc_benchmark(lines $<TARGET_FILE:bench_plan>)

add_executable(bench_control bench_control.cpp)
target_link_libraries(bench_control PRIVATE mc_control mc_sim)
target_include_directories(bench_control PRIVATE ${PROJECT_SOURCE_DIR}/test/control ${PROJECT_SOURCE_DIR}/test/support)
target_compile_definitions(bench_control PRIVATE MC_CONFIG_DIR="${MC_CONFIG_DIR}")
mc_benchmark(lines $<TARGET_FILE:bench_control>)

add_executable(bench_climb bench_climb.cpp)
target_link_libraries(bench_climb PRIVATE mc_control mc_sim)
target_include_directories(bench_climb PRIVATE ${PROJECT_SOURCE_DIR}/test/control ${PROJECT_SOURCE_DIR}/test/support)
target_compile_definitions(bench_climb PRIVATE MC_CONFIG_DIR="${MC_CONFIG_DIR}")
mc_benchmark(lines $<TARGET_FILE:bench_climb>)

# Perception (Sec. II): our segmentation against PCL's organized plane extraction, the map, the camera
add_executable(bench_perception bench_perception.cpp)
target_link_libraries(bench_perception PRIVATE mc_perception_scene mc_pcl_plane_baseline ${OPENCV_CORE_LIBRARY})
target_include_directories(bench_perception SYSTEM PRIVATE ${OPENCV_INCLUDE_DIR})
target_compile_definitions(bench_perception PRIVATE MC_CONFIG_DIR="${MC_CONFIG_DIR}")
mc_benchmark(lines $<TARGET_FILE:bench_perception>)

# Footstep planning (Sec. III): has_support() over a stepping-stone field
add_executable(bench_steps bench_steps.cpp)
target_link_libraries(bench_steps PRIVATE mc_steps)
mc_benchmark(lines $<TARGET_FILE:bench_steps>)
# ... and whole plans with TORO's capability map (built on the first run when missing or stale)
add_executable(bench_step_plan bench_step_plan.cpp)
target_link_libraries(bench_step_plan PRIVATE mc_steps mc_model mc_model_file mc_capability_config)
mc_benchmark(lines $<TARGET_FILE:bench_step_plan> ${MC_CONFIG_DIR}/robots/toro/toro.urdf
  ${MC_CONFIG_DIR}/robots/toro/capability.yaml ${MC_CONFIG_DIR}/robots/toro/capability_map.txt)
# ... and multi-contact plans over the planner's terrain families, footsteps from that map
add_executable(bench_plan_family bench_plan_family.cpp)
target_link_libraries(bench_plan_family PRIVATE mc_families mc_sim mc_model mc_model_file mc_capability_config)
target_include_directories(bench_plan_family PRIVATE ${PROJECT_SOURCE_DIR}/test/support ${PROJECT_SOURCE_DIR}/test/libmc)
target_compile_definitions(bench_plan_family PRIVATE MC_CONFIG_DIR="${MC_CONFIG_DIR}")
# 3 cases per family keep it within the bench's time (10 took 25 minutes); MC_PLAN_FAMILY_CASES
# for more
mc_benchmark(lines env MC_PLAN_FAMILY_CASES=3 $<TARGET_FILE:bench_plan_family> ${MC_CONFIG_DIR}/robots/toro/toro.urdf
  ${MC_CONFIG_DIR}/robots/toro/capability.yaml ${MC_CONFIG_DIR}/robots/toro/capability_map.txt)

add_executable(bench_climb_family bench_climb_family.cpp)
target_link_libraries(bench_climb_family PRIVATE mc_families mc_control mc_sim mc_model mc_model_file mc_capability_config)
target_include_directories(bench_climb_family PRIVATE ${PROJECT_SOURCE_DIR}/test/control ${PROJECT_SOURCE_DIR}/test/support
  ${PROJECT_SOURCE_DIR}/test/libmc)
target_compile_definitions(bench_climb_family PRIVATE MC_CONFIG_DIR="${MC_CONFIG_DIR}")
# 2 cases per family within the bench's time; MC_CLIMB_FAMILY_CASES for more
mc_benchmark(lines env MC_CLIMB_FAMILY_CASES=2 $<TARGET_FILE:bench_climb_family> ${MC_CONFIG_DIR}/robots/toro/toro.urdf
  ${MC_CONFIG_DIR}/robots/toro/capability.yaml ${MC_CONFIG_DIR}/robots/toro/capability_map.txt)

# the largest packet loss the balancing robot survives, over two network namespaces (root)
mc_benchmark(lines env MC_ROOT=${PROJECT_SOURCE_DIR} MC_BUILD_DIR=${PROJECT_BINARY_DIR}
  MC_TEST_LOSS_NETNS=$<TARGET_FILE:test_loss_netns> bash ${CMAKE_CURRENT_SOURCE_DIR}/loss_survived.sh)

# the fuzz campaign at bench scale: 3600 messages on each of the 14 channels (50 400 and fragments)
mc_benchmark(lines bash ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh ${PROJECT_BINARY_DIR} --messages 3600 --port 7798)

# The viewer in headless Chromium (test/viewer/page_info.cjs): frame rate, latency, bytes.
find_package(nlohmann_json 3.10 REQUIRED)
add_executable(bench_viewer bench_viewer.cpp)
target_link_libraries(bench_viewer PRIVATE mc_lcmtypes mc_model mc_sim nlohmann_json::nlohmann_json)
target_include_directories(bench_viewer PRIVATE ${PROJECT_SOURCE_DIR}/test/support ${PROJECT_SOURCE_DIR}/sim/bullet_sim)
target_compile_definitions(bench_viewer PRIVATE MC_CONFIG_DIR="${MC_CONFIG_DIR}" MC_BUILD_DIR="${PROJECT_BINARY_DIR}"
  MC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MC_VIEWER="$<TARGET_FILE:viewer>" MC_MODEL_PUBLISHER="$<TARGET_FILE:model_publisher>")
add_dependencies(bench_viewer viewer model_publisher)
mc_benchmark(lines $<TARGET_FILE:bench_viewer>)
# Fig. 1 end to end on seeded variations of the building stairs (scripts/lib/e2e_bench.py:
# $MC_E2E_SEEDS runs, 2 by default for the bench's time budget)
mc_benchmark(lines python3 ${PROJECT_SOURCE_DIR}/scripts/lib/e2e_bench.py ${PROJECT_SOURCE_DIR})
# mc replay --check of every computing service over the recorded lockstep run of udp.EndToEndUdp
mc_benchmark(lines env MC_ROOT=${PROJECT_SOURCE_DIR} MC_BUILD_DIR=${PROJECT_BINARY_DIR}
  bash ${CMAKE_CURRENT_SOURCE_DIR}/replay_check.sh)
get_property(manifest GLOBAL PROPERTY MC_BENCH_MANIFEST)
list(JOIN manifest "\n" manifest)
file(GENERATE OUTPUT ${PROJECT_BINARY_DIR}/bench/manifest.txt CONTENT "${manifest}\n")
