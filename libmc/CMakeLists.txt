# libmc: the algorithms. No LCM, no I/O beyond reading model files.



add_library(mc_model
  src/model/model.cpp
  src/model/urdf_loader.cpp
  src/model/kinematics.cpp
  src/model/com_coordinates.cpp
  src/model/plausibility.cpp)
target_include_directories(mc_model PUBLIC include)
target_link_libraries(mc_model PUBLIC Eigen3::Eigen PRIVATE urdfdom::urdfdom_model tinyxml console_bridge)

add_library(mc_qp src/qp/qp_solver.cpp)
target_include_directories(mc_qp PUBLIC include)
target_link_libraries(mc_qp PUBLIC Eigen3::Eigen)

add_library(mc_force src/contact/contact_model.cpp src/force/force_distribution.cpp)
target_include_directories(mc_force PUBLIC include)
target_link_libraries(mc_force PUBLIC mc_model mc_qp)

# FCL stays inside this library (its headers are slow to compile and drag in Eigen variants).
find_package(fcl 0.7 REQUIRED)
add_library(mc_collision src/collision/collision_checker.cpp)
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

# Multi-contact balancing (Sec. VI, eqs. 23-28) and plan references.
add_library(mc_control src/control/balance_controller.cpp src/control/plan_reference.cpp src/control/plan_follower.cpp
  src/control/supervisor.cpp)
target_include_directories(mc_control PUBLIC include)
target_link_libraries(mc_control PUBLIC mc_force mc_plan)
