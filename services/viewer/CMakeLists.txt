# viewer: libwebsockets serves the page (web/) and its WebSocket; nlohmann/json writes the messages.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LWS REQUIRED IMPORTED_TARGET libwebsockets)
find_package(nlohmann_json 3.10 REQUIRED)
add_executable(viewer main.cpp web_server.cpp viewer_json.cpp log_player.cpp)
target_link_libraries(viewer PRIVATE mc_runtime mc_convert mc_model PkgConfig::LWS nlohmann_json::nlohmann_json)
target_compile_definitions(viewer PRIVATE MC_VIEWER_WEB_DIR="${CMAKE_CURRENT_SOURCE_DIR}/web")
