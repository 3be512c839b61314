// viewer: the pipeline in a browser. Subscribes to what the robot, its map and its plans are
// and serves a three.js page (web/) over HTTP with a WebSocket stream of them (web_server.hpp);
// `scripts/mc view` starts it and prints the address. With `log`, it plays a recorded LCM log
// itself instead (log_player.hpp; the page has play, pause, speed and seek) and hears nothing
// from the bus. Nothing is published but MC_STATUS.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "log_player.hpp"
#include "mc/convert/robot_state.hpp"
#include "mc/model/kinematics.hpp"
#include "mc/model/urdf_loader.hpp"
#include "mc/runtime/service.hpp"
#include "viewer_json.hpp"
#include "web_server.hpp"

namespace {

using mc::rt::Service;

// From the bus, or only from the log player (Service::handle).
template <class T>
void listen(Service& svc, bool from_log, const std::string& channel, Service::Handler<T> handler) {
  if (from_log)
    svc.handle<T>(channel, std::move(handler));
  else
    svc.subscribe<T>(channel, std::move(handler));
}

int64_t wall_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

mc::rt::ConfigSchema schema() {
  mc::rt::ConfigSchema s;
  s.add("bind", std::string("127.0.0.1"), "address the page is served on (127.0.0.1: this machine only)");
  s.add("port", int64_t{8765}, "TCP port of the page and its WebSocket (0: any free port, see MC_STATUS)", 0.0,
        65535.0);
  s.add("log", std::string(), "an LCM log to play instead of listening to the bus ('' = live; scripts/mc view LOG)");
  s.add("web_root", std::string(), "directory of the page ('' = the source tree's services/viewer/web)");
  s.add("max_state_rate", 60.0, "[Hz] robot states sent to each browser at most (the newest; older are skipped)", 1.0,
        1000.0);
  s.add("status_period", 0.5, "[s] of wall time between status updates (heartbeats, controller, mission)", 0.05, 60.0);
  s.add("depth_stride", int64_t{8}, "CAMERA_DEPTH shown as every n-th pixel's point (8: 80 x 60 of 640 x 480)", 1.0,
        64.0);
  s.add("depth_period", 0.2, "[s] of wall time between point clouds sent (the newest image)", 0.0, 60.0);
  s.add("plan_points", int64_t{600}, "CoM path points sent of a plan at most", 2.0, 100000.0);
  s.add("plan_stances", int64_t{40}, "stance ghosts sent of a plan at most", 0.0, 1000.0);
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  return mc::rt::run_service(
      {"viewer", "Serves a 3D view of the robot, scene, map, plans and status to browsers (HTTP + WebSocket)."},
      schema(), argc, argv, [](Service& svc) {
        const mc::rt::Config& c = svc.config();
        mc::viewer::WebServerOptions web;
        web.bind = c.get<std::string>("bind");
        web.port = static_cast<int>(c.get<int64_t>("port"));
        web.root = c.get<std::string>("web_root").empty() ? std::string(MC_VIEWER_WEB_DIR) : c.path("web_root");
        web.max_state_rate = c.get<double>("max_state_rate");
        mc::viewer::WebServer server(web);
        const std::string url = "http://" + web.bind + ":" + std::to_string(server.port()) + "/";
        svc.set_state(Service::State::kOk, "serving " + url);
        std::printf("viewer: %s\n", url.c_str());
        std::fflush(stdout);

        const bool from_log = !c.get<std::string>("log").empty();
        const int plan_points = static_cast<int>(c.get<int64_t>("plan_points"));
        const int plan_stances = static_cast<int>(c.get<int64_t>("plan_stances"));
        std::shared_ptr<const mc::Model> model;
        std::optional<mc::Data> data;
        std::string model_hash;
        std::map<std::string, double> friction;  // of the SCENE shapes: the friction cones
        std::vector<std::string> joint_names;
        int64_t last_state_utime = 0;
        const int64_t state_period_us = static_cast<int64_t>(0.5e6 / web.max_state_rate);  // twice the browsers' rate

        listen<mc::robot_model_t>(
            svc, from_log, mc::channels::ROBOT_MODEL, [&](const mc::robot_model_t& m, const mc::rt::Received&) {
              if (m.content_hash == model_hash) return;
              model_hash = m.content_hash;
              server.set_layer("model", mc::viewer::model_json(m));
              try {
                model = std::make_shared<const mc::Model>(mc::load_urdf_string(m.urdf, "ROBOT_MODEL " + m.robot_name));
                data.emplace(*model);
              } catch (const std::exception& e) {
                model.reset();
                data.reset();
                svc.report(std::string("ROBOT_MODEL: no CoM or ghosts: ") + e.what());
              }
            });
        listen<mc::robot_state_t>(svc, from_log, mc::channels::EST_ROBOT_STATE,
                                  [&](const mc::robot_state_t& s, const mc::rt::Received& r) {
                                    // States at twice the browsers' rate by state time (1 kHz from the simulator).
                                    if (s.utime >= last_state_utime && s.utime - last_state_utime < state_period_us)
                                      return;
                                    last_state_utime = s.utime;
                                    if (s.joint_name != joint_names) {
                                      joint_names = s.joint_name;
                                      server.set_layer("joint_names", mc::viewer::joint_names_json(s));
                                    }
                                    double com[3] = {NAN, NAN, NAN};
                                    if (model && mc::convert::check_joints(*model, s).empty()) {
                                      const mc::convert::RobotState st = mc::convert::to_state(*model, s);
                                      mc::forward_kinematics(*model, *data, st.config);
                                      mc::center_of_mass(*model, *data);
                                      for (int k = 0; k < 3; ++k) com[k] = data->com[k];
                                    }
                                    server.set_state(mc::viewer::state_json(s, com, r.receive_utime, friction));
                                  });
        const int depth_stride = static_cast<int>(c.get<int64_t>("depth_stride"));
        const auto depth_period_us = static_cast<int64_t>(c.get<double>("depth_period") * 1e6);
        int64_t last_depth_us = 0;
        listen<mc::depth_image_t>(svc, from_log, mc::channels::CAMERA_DEPTH,
                                  [&](const mc::depth_image_t& m, const mc::rt::Received& r) {
                                    if (r.receive_utime - last_depth_us < depth_period_us)
                                      return;  // decoding every frame is wasted
                                    last_depth_us = r.receive_utime;
                                    std::string error;
                                    std::string points = mc::viewer::depth_points_json(m, depth_stride, error);
                                    if (!error.empty())
                                      svc.report("CAMERA_DEPTH not shown: " + error);
                                    else
                                      server.set_layer("depth", std::move(points));
                                  });
        listen<mc::scene_t>(svc, from_log, mc::channels::SCENE, [&](const mc::scene_t& m, const mc::rt::Received&) {
          server.set_layer("scene", mc::viewer::scene_json(m));
          friction.clear();
          for (const mc::shape_t& shape : m.shapes) friction[shape.name] = shape.friction;
        });
        listen<mc::surface_map_t>(svc, from_log, mc::channels::SURFACE_MAP,
                                  [&](const mc::surface_map_t& m, const mc::rt::Received&) {
                                    server.set_layer("surfaces", mc::viewer::surfaces_json(m));
                                  });
        listen<mc::obstacle_map_t>(svc, from_log, mc::channels::OBSTACLE_MAP,
                                   [&](const mc::obstacle_map_t& m, const mc::rt::Received&) {
                                     server.set_layer("obstacles", mc::viewer::obstacles_json(m));
                                   });
        listen<mc::footstep_plan_t>(svc, from_log, mc::channels::FOOTSTEP_PLAN,
                                    [&](const mc::footstep_plan_t& m, const mc::rt::Received&) {
                                      server.set_layer("footsteps", mc::viewer::footsteps_json(m));
                                    });
        listen<mc::whole_body_plan_t>(
            svc, from_log, mc::channels::WHOLE_BODY_PLAN, [&](const mc::whole_body_plan_t& m, const mc::rt::Received&) {
              const bool same_model = model && m.model_hash == model_hash;
              server.set_layer("plan",
                               mc::viewer::plan_json(m, same_model ? model.get() : nullptr, plan_points, plan_stances));
            });
        std::optional<mc::controller_status_t> controller;
        std::optional<mc::mission_status_t> mission;
        std::map<std::string, std::pair<mc::service_status_t, double>> services;  // status, wall time received
        listen<mc::controller_status_t>(
            svc, from_log, mc::channels::CONTROLLER_STATUS,
            [&](const mc::controller_status_t& m, const mc::rt::Received&) { controller = m; });
        listen<mc::mission_status_t>(svc, from_log, mc::channels::MISSION_STATUS,
                                     [&](const mc::mission_status_t& m, const mc::rt::Received&) { mission = m; });
        listen<mc::service_status_t>(
            svc, from_log, mc::channels::MC_STATUS, [&](const mc::service_status_t& m, const mc::rt::Received& r) {
              services[m.name] = {m, r.receive_utime * 1e-6};
              if (services.size() > 64) {  // names are whatever arrives: keep the 64 heard from last
                auto oldest = services.begin();
                for (auto it = services.begin(); it != services.end(); ++it)
                  if (it->second.second < oldest->second.second) oldest = it;
                services.erase(oldest);
              }
            });

        // The log player: the page's commands (play, pause, speed, seek) queued by the server's
        // thread, carried out on this one, with the events due.
        std::unique_ptr<mc::viewer::LogPlayer> player;
        std::mutex commands_mutex;
        std::deque<nlohmann::json> commands;
        if (from_log) {
          const std::set<std::string> shown = {
              mc::channels::ROBOT_MODEL,    mc::channels::EST_ROBOT_STATE, mc::channels::CAMERA_DEPTH,
              mc::channels::SCENE,          mc::channels::SURFACE_MAP,     mc::channels::OBSTACLE_MAP,
              mc::channels::FOOTSTEP_PLAN,  mc::channels::WHOLE_BODY_PLAN, mc::channels::CONTROLLER_STATUS,
              mc::channels::MISSION_STATUS, mc::channels::MC_STATUS};
          std::set<std::string> layers = shown;
          layers.erase(mc::channels::EST_ROBOT_STATE);
          layers.erase(mc::channels::CAMERA_DEPTH);
          const std::string path = c.path("log");
          player = std::make_unique<mc::viewer::LogPlayer>(path, shown, layers);
          svc.set_state(Service::State::kOk, "playing " + path + " (" + std::to_string(player->events()) + " events, " +
                                                 std::to_string(player->duration()) + " s) on " + url);
          server.on_message([&](const std::string& text) {
            nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
            if (!j.is_object()) return;  // not a command: ignored
            std::lock_guard<std::mutex> lock(commands_mutex);
            if (commands.size() < 100) commands.push_back(std::move(j));
          });
        }
        auto deliver = [&](const std::string& channel, const void* bytes, size_t size, int64_t utime) {
          svc.deliver(channel, bytes, size, utime);
        };
        if (player) {
          player->seek(0, wall_us() * 1e-6, deliver);
          player->play(wall_us() * 1e-6);
          double since_playback = 1e9;
          svc.every(0.01, [&] {
            const double now = wall_us() * 1e-6;
            std::deque<nlohmann::json> todo;
            {
              std::lock_guard<std::mutex> lock(commands_mutex);
              todo.swap(commands);
            }
            for (const nlohmann::json& cmd : todo) {
              const std::string what = cmd.value("cmd", "");
              if (what == "play") player->play(now);
              if (what == "pause") player->pause();
              if (what == "speed" && cmd.contains("value") && cmd["value"].is_number())
                player->set_speed(cmd["value"].get<double>(), now);
              if (what == "seek" && cmd.contains("time") && cmd["time"].is_number())
                player->seek(cmd["time"].get<double>(), now, deliver);
              since_playback = 1e9;  // the page sees the change at once
            }
            player->poll(now, deliver);
            since_playback += 0.01;
            if (since_playback >= 0.2) {
              since_playback = 0;
              server.set_layer("playback", nlohmann::json{{"type", "playback"},
                                                          {"duration", player->duration()},
                                                          {"time", player->time()},
                                                          {"playing", player->playing()},
                                                          {"speed", player->speed()}}
                                               .dump());
            }
          });
        }
        // Heartbeats age by the log's clock when playing one.
        auto now_s = [&] { return player ? (player->start_utime() + player->time() * 1e6) * 1e-6 : wall_us() * 1e-6; };

        int64_t bytes_before = 0;
        const double status_period = c.get<double>("status_period");
        double since_report = 0;
        svc.every(status_period, [&] {
          const double now = now_s();
          std::map<std::string, std::pair<mc::service_status_t, double>> aged;
          for (const auto& [name, entry] : services) aged[name] = {entry.first, now - entry.second};
          server.set_layer("status", mc::viewer::status_json(aged, controller ? &*controller : nullptr,
                                                             mission ? &*mission : nullptr));
          since_report += status_period;
          if (since_report < 2.0) return;
          const mc::viewer::WebServer::Stats st = server.stats();
          char line[256];
          std::snprintf(line, sizeof line, "serving %s: %d browsers, %.1f kB/s, %lld states sent, %lld skipped",
                        url.c_str(), st.browsers, (st.bytes_sent - bytes_before) / since_report / 1e3,
                        static_cast<long long>(st.states_sent), static_cast<long long>(st.states_skipped));
          bytes_before = st.bytes_sent;
          since_report = 0;
          if (svc.state() == Service::State::kOk && !player) svc.set_state(Service::State::kOk, line);
        });
        return svc.run();
      });
}
