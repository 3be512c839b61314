// model_publisher: republishes the robot description on ROBOT_MODEL, since LCM has no
// latched topics. The file is re-read when it changes; a broken edit keeps the last good model.
#include <sys/stat.h>

#include "mc/robot_model_t.hpp"
#include "mc/runtime/service.hpp"
#include "model_file.hpp"

namespace {

int64_t mtime_ns(const std::string& path) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) return -1;
  return static_cast<int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec;
}

}  // namespace

int main(int argc, char** argv) {
  mc::rt::ConfigSchema schema;
  schema.add("urdf", std::string(), "URDF file, relative to the config file's directory (required)");
  schema.add("rate", 1.0, "publication rate [Hz]", 0.01, 100.0);

  return mc::rt::run_service(
      {"model_publisher", "Republishes the robot model (URDF) on ROBOT_MODEL."}, schema, argc, argv,
      [](mc::rt::Service& svc) {
        const std::string path = svc.config().path("urdf");
        if (path.empty()) throw std::runtime_error("config key 'urdf' is not set: which robot? (see config/services/)");
        mc::RobotModelFile model = mc::read_robot_model(path);  // a missing or broken file stops us here
        int64_t loaded_mtime = mtime_ns(path);
        svc.log().info("publishing " + model.robot_name + " from " + path + " (hash " + model.content_hash + ")");
        for (const std::string& w : model.warnings) svc.report(path + ": " + w);
        for (const std::string& n : model.notes) svc.log().info(path + ": " + n);

        auto publish = [&] {
          if (const int64_t m = mtime_ns(path); m != loaded_mtime) {
            loaded_mtime = m;
            try {
              model = mc::read_robot_model(path);
              svc.set_state(mc::rt::Service::State::kOk, "reloaded " + path + " (hash " + model.content_hash + ")");
            } catch (const std::exception& e) {
              svc.report(std::string(e.what()) + "; still publishing the last good model");
            }
          }
          mc::robot_model_t msg;
          msg.utime = mc::rt::wall_utime();
          msg.robot_name = model.robot_name;
          msg.urdf = model.urdf;
          msg.content_hash = model.content_hash;
          svc.publish(mc::channels::ROBOT_MODEL, msg);
        };
        publish();
        svc.every(1.0 / svc.config().get<double>("rate"), publish);
        return svc.run();
      });
}
