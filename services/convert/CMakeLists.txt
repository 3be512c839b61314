# Conversions between LCM messages and libmc types, shared by the services (libmc knows no LCM).
add_library(mc_convert src/geometry.cpp src/contacts.cpp src/robot_state.cpp src/scene.cpp src/plan.cpp
  src/perception.cpp)
target_include_directories(mc_convert PUBLIC include)
target_link_libraries(mc_convert PUBLIC mc_lcmtypes mc_plan mc_perception PRIVATE ZLIB::ZLIB)
