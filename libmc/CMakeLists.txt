# libmc: the algorithms. No LCM, no I/O beyond reading model files.



# Collision meshes: assimp reads them, qhull makes their convex hulls (docs/DEPENDENCIES.md)
find_package(assimp REQUIRED)
find_package(Qhull REQUIRED)
add_library(mc_model
  src/model/model.cpp
  src/model/urdf_loader.cpp
  src/model/mesh_file.cpp
  src/model/convex_hull.cpp
  src/model/kinematics.cpp
  src/model/com_coordinates.cpp
  src/model/centroidal.cpp
  src/model/plausibility.cpp)
target_include_directories(mc_model PUBLIC include)
target_link_libraries(mc_model PUBLIC Eigen3::Eigen PRIVATE urdfdom::urdfdom_model tinyxml console_bridge assimp::assimp
  Qhull::qhull_r)

add_library(mc_qp src/qp/qp_solver.cpp)
target_include_directories(mc_qp PUBLIC include)
target_link_libraries(mc_qp PUBLIC Eigen3::Eigen)

add_library(mc_force src/contact/contact_model.cpp src/force/force_distribution.cpp src/force/centred_wrenches.cpp)
target_include_directories(mc_force PUBLIC include)
target_link_libraries(mc_force PUBLIC mc_model mc_qp)

# FCL stays inside this library (its headers are slow to compile and drag in Eigen variants).
find_package(fcl 0.7 REQUIRED)
add_library(mc_collision src/collision/collision_checker.cpp src/collision/support_solid.cpp)
target_include_directories(mc_collision PUBLIC include)
target_link_libraries(mc_collision PUBLIC mc_model PRIVATE fcl)

add_library(mc_stance src/stance/hierarchical_ik.cpp)
target_include_directories(mc_stance PUBLIC include)
target_link_libraries(mc_stance PUBLIC mc_force mc_collision)

# OMPL stays inside src/cbirrt/cbirrt.cpp (its CMake config gives variables, no target).
find_package(ompl REQUIRED)
add_library(mc_cbirrt src/cbirrt/closed_chain.cpp src/cbirrt/cbirrt.cpp)
target_include_directories(mc_cbirrt PUBLIC include)
target_include_directories(mc_cbirrt SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
# OMPL_LIBRARIES also lists Boost's development .so files, which Debian's libompl-dev does not
# install; libompl.so itself carries its Boost dependencies.
list(GET OMPL_LIBRARIES 0 OMPL_LIBRARY)
target_link_libraries(mc_cbirrt PUBLIC mc_force mc_collision PRIVATE ${OMPL_LIBRARY})

# Plans through contact sequences (Sec. V-D) and their timing (Sec. VI).
add_library(mc_plan src/plan/contact_sequence.cpp src/plan/min_jerk.cpp src/plan/sequence_planner.cpp)
target_include_directories(mc_plan PUBLIC include)
target_link_libraries(mc_plan PUBLIC mc_stance mc_cbirrt)

# Footstep planning (Sec. III): the steps of the capability map, has_support(), Alg. 2.
add_library(mc_steps src/steps/step_set.cpp src/steps/support_index.cpp src/steps/footstep_search.cpp
  src/steps/capability_map.cpp src/steps/terrain_family.cpp src/steps/subgoal.cpp)
target_include_directories(mc_steps PUBLIC include)
target_link_libraries(mc_steps PUBLIC mc_stance Threads::Threads)

# Terrain families as multi-contact planning problems (Sec. III -> V): tests and benches.
add_library(mc_families src/families/terrain_problem.cpp)
target_include_directories(mc_families PUBLIC include)
target_link_libraries(mc_families PUBLIC mc_steps mc_plan)

# Multi-contact balancing (Sec. VI, eqs. 23-28) and plan references.
add_library(mc_control src/control/balance_controller.cpp src/control/plan_reference.cpp src/control/plan_follower.cpp
  src/control/supervisor.cpp)
target_include_directories(mc_control PUBLIC include)
target_link_libraries(mc_control PUBLIC mc_force mc_plan)

# Perception (Sec. II): rendering and sensor model for the simulated camera, surface segmentation
# and mapping. OpenCV stays inside src/perception (smoothing, box filters, contours).
# Debian's libopencv-imgproc-dev ships headers and libraries but no CMake config (that comes
# with the full libopencv-dev): find the two libraries directly.
find_path(OPENCV_INCLUDE_DIR opencv2/imgproc.hpp PATH_SUFFIXES opencv4 REQUIRED)
find_library(OPENCV_CORE_LIBRARY opencv_core REQUIRED)
find_library(OPENCV_IMGPROC_LIBRARY opencv_imgproc REQUIRED)
add_library(mc_perception src/perception/camera.cpp src/perception/depth_renderer.cpp
  src/perception/depth_sensor_model.cpp src/perception/depth_multipliers.cpp src/perception/robot_primitives.cpp
  src/perception/point_cloud.cpp src/perception/normals.cpp src/perception/flood_fill.cpp
  src/perception/region_growing.cpp src/perception/region_merging.cpp src/perception/surface_boundary.cpp src/perception/surface_segmenter.cpp
  src/perception/segmentation_metrics.cpp src/perception/surface_map.cpp
  src/perception/map_alignment.cpp src/perception/obstacle_grid.cpp
  src/perception/depth_calibration.cpp src/perception/self_filter.cpp src/perception/body_free_space.cpp)
target_include_directories(mc_perception PUBLIC include)
target_include_directories(mc_perception SYSTEM PRIVATE ${OPENCV_INCLUDE_DIR})
target_link_libraries(mc_perception PUBLIC mc_model PRIVATE ${OPENCV_IMGPROC_LIBRARY} ${OPENCV_CORE_LIBRARY})
# Per-pixel loops: let the compiler vectorise them (GCC's -O2 keeps to its cheapest cost model; sqrt
# only vectorises when it need not set errno; float sums only where `omp simd` allows reordering them:
# -fopenmp-simd reads those pragmas and needs no OpenMP runtime).
target_compile_options(mc_perception PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O3> -fno-math-errno -fno-trapping-math
                                             -fopenmp-simd)
