// mc_report LOG OUTDIR: the report of a recorded run (the demo's stairs climb): planned versus
// executed CoM (like the paper's Fig. 8) with the plans' footholds, the contacts (contact_report.hpp:
// normal and tangential forces, friction cone use, centres of pressure, planned against measured
// wrenches, slides), joint torques against their limits, the CoM error, every time plot banded by
// contact phase; CSV files, PNG plots (gnuplot) and one HTML page in OUTDIR.
#include <lcm/lcm-cpp.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "contact_report.hpp"
#include "map_report.hpp"
#include "mc/channels.hpp"
#include "mc/controller_status_t.hpp"
#include "mc/convert/robot_state.hpp"
#include "mc/footstep_plan_t.hpp"
#include "mc/model/kinematics.hpp"
#include "mc/model/urdf_loader.hpp"
#include "mc/robot_model_t.hpp"
#include "mc/robot_state_t.hpp"
#include "mc/scene_t.hpp"
#include "mc/surface_map_t.hpp"
#include "mc/whole_body_plan_t.hpp"

namespace {

template <class T>
bool decode(const lcm::LogEvent* e, T& msg) {
  return msg.decode(e->data, 0, e->datalen) == e->datalen;
}

const char* kPlot = R"GP(set terminal pngcairo size 1000,600 noenhanced
set datafile separator ","
set key outside right
set grid
set output "com_xz.png"
set title "CoM in the sagittal plane: planned waypoints and executed"
set xlabel "x [m]"; set ylabel "z [m]"
set size ratio -1
plot "steps.csv" using 1:3:($2-$1):(0) with vectors nohead lw 5 lc rgb "gray" title "footholds (the plans' soles)", \
     "plan.csv" using 2:4 with linespoints pt 7 ps 0.4 title "planned (waypoints)", \
     "com.csv" using 2:4 with lines lw 2 title "executed"
set size noratio
load "phases.gp"
set output "com_t.png"
set title "CoM against time"
set xlabel "t [s]"; set ylabel "[m]"
plot "com.csv" using 1:2 with lines title "x executed", "com.csv" using 1:5 with lines dt 2 title "x planned", \
     "com.csv" using 1:3 with lines title "y executed", "com.csv" using 1:6 with lines dt 2 title "y planned", \
     "com.csv" using 1:4 with lines title "z executed", "com.csv" using 1:7 with lines dt 2 title "z planned"
load "contacts.gp"
unset object
load "map.gp"
load "phases.gp"
set output "com_error.png"
set title "CoM error |x_c desired - actual| (the controller's)"
set ylabel "[mm]"
plot "com.csv" using 1:(1000*sqrt(($5-$2)**2 + ($6-$3)**2 + ($7-$4)**2)) with lines notitle
set output "torques.png"
set title "Joint torques against their limits"
set ylabel "|tau| / limit"
set yrange [0:1.05]
plot "torques.csv" using 1:2 with lines lw 2 title "largest", for [i=3:8] "torques.csv" using 1:i with lines title columnheader(i)
unset object
set output "torque_peaks.png"
set title "Peak joint torque against its limit, every joint"
set style fill solid 0.6
set boxwidth 0.7
set xtics rotate by -60 font ",8"
set ylabel "max |tau| / limit"
set xlabel ""
plot "torque_peaks.csv" using 0:2:xtic(1) with boxes notitle
)GP";

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: mc_report LOG OUTDIR\n");
    return 2;
  }
  const std::string out = argv[2];
  // the run starts at the last reset of the simulator (its state time going back)
  int64_t start_event = 0;
  {
    lcm::LogFile scan(argv[1], "r");
    if (!scan.good()) {
      std::fprintf(stderr, "mc_report: cannot read %s\n", argv[1]);
      return 1;
    }
    int64_t last = -1;
    for (const lcm::LogEvent* e = scan.readNextEvent(); e; e = scan.readNextEvent()) {
      mc::robot_state_t m;
      if (e->channel != mc::channels::EST_ROBOT_STATE || !decode(e, m)) continue;
      if (m.utime < last) start_event = e->eventnum;
      last = m.utime;
    }
  }
  lcm::LogFile log(argv[1], "r");
  std::unique_ptr<mc::Model> model;
  std::unique_ptr<mc::Data> data;
  std::unique_ptr<mc::report::ContactReport> contacts;
  mc::report::MapReport map;
  std::ofstream com(out + "/com.csv"), torques(out + "/torques.csv");
  std::string plan = "t,x,y,z\n";  // of the last plan
  com << "t,x,y,z,x_planned,y_planned,z_planned\n";
  mc::Vec3 last_com = mc::Vec3::Zero();
  double t0 = -1, max_error = 0, final_t = 0;
  int64_t states = 0;
  std::string final_mode, final_message;
  bool fell = false;  // the controller said FALLEN at some time
  mc::Vec3 final_left = mc::Vec3::Zero(), final_right = mc::Vec3::Zero();
  int plans = 0;
  std::vector<double> peaks;  // per joint: the largest |tau| / limit of the run
  for (const lcm::LogEvent* e = log.readNextEvent(); e; e = log.readNextEvent()) {
    if (e->channel == mc::channels::ROBOT_MODEL && !model) {
      mc::robot_model_t m;
      if (!decode(e, m)) continue;
      model = std::make_unique<mc::Model>(mc::load_urdf_string(m.urdf, "ROBOT_MODEL"));
      data = std::make_unique<mc::Data>(*model);
      contacts = std::make_unique<mc::report::ContactReport>(*model);
      torques << "t,largest";
      for (int j = 0; j < 6 && j < model->nq(); ++j) torques << "," << model->joints[j].name;
      torques << "\n";
    } else if (e->channel == mc::channels::EST_ROBOT_STATE && model && e->eventnum >= start_event) {
      mc::robot_state_t m;
      if (!decode(e, m) || !mc::convert::check_joints(*model, m).empty()) continue;
      if (t0 < 0) t0 = static_cast<double>(m.utime) * 1e-6;
      const double t = static_cast<double>(m.utime) * 1e-6 - t0;
      const mc::convert::RobotState s = mc::convert::to_state(*model, m);
      mc::forward_kinematics(*model, *data, s.config);
      mc::center_of_mass(*model, *data);
      last_com = data->com;
      final_t = t;
      final_left = mc::frame_pose(*model, *data, model->frame("l_sole")).p;
      final_right = mc::frame_pose(*model, *data, model->frame("r_sole")).p;
      if (states++ % 10) continue;  // 100 Hz is plenty for the plots
      contacts->on_state(t, m, *data);
      double largest = 0;
      peaks.resize(static_cast<size_t>(model->nq()), 0.0);
      for (int j = 0; j < model->nq(); ++j)
        if (model->joints[j].effort_limit > 0) {
          const double r = std::fabs(s.tau[j]) / model->joints[j].effort_limit;
          largest = std::max(largest, r);
          peaks[j] = std::max(peaks[j], r);
        }
      torques << t << "," << largest;
      for (int j = 0; j < 6 && j < model->nq(); ++j)
        torques << "," << std::fabs(s.tau[j]) / std::max(1e-9, model->joints[j].effort_limit);
      torques << "\n";
    } else if (e->channel == mc::channels::CONTROLLER_STATUS && t0 >= 0) {
      mc::controller_status_t m;
      if (!decode(e, m)) continue;
      const mc::Vec3 err(m.com_error[0], m.com_error[1], m.com_error[2]);
      const mc::Vec3 planned = last_com + err;
      max_error = std::max(max_error, err.norm());
      com << final_t << "," << last_com.x() << "," << last_com.y() << "," << last_com.z() << "," << planned.x() << ","
          << planned.y() << "," << planned.z() << "\n";
      if (contacts) contacts->on_status(static_cast<double>(m.utime) * 1e-6 - t0, m);
      final_mode = std::to_string(m.mode);
      fell = fell || m.mode == mc::controller_status_t::FALLEN;
      final_message = m.message;
    } else if (e->channel == mc::channels::SCENE) {
      mc::scene_t m;
      if (decode(e, m)) map.on_scene(m);
    } else if (e->channel == mc::channels::SURFACE_MAP) {
      mc::surface_map_t m;
      if (decode(e, m)) map.on_map(m);
    } else if (e->channel == mc::channels::FOOTSTEP_PLAN) {
      mc::footstep_plan_t m;
      if (decode(e, m)) map.on_footstep_plan(m);
    } else if (e->channel == mc::channels::WHOLE_BODY_PLAN) {
      mc::whole_body_plan_t m;
      if (!decode(e, m)) continue;
      map.on_contact_plan_time(m.planning_time);
      if (m.status != mc::whole_body_plan_t::OK) continue;
      if (contacts) contacts->on_plan(m);
      ++plans;
      plan = "t,x,y,z\n";
      for (const auto& w : m.waypoints)
        plan += std::to_string(w.time) + "," + std::to_string(w.com_position[0]) + "," +
                std::to_string(w.com_position[1]) + "," + std::to_string(w.com_position[2]) + "\n";
    }
  }
  com.close(), torques.close();
  std::ofstream(out + "/plan.csv") << plan;
  if (!model) {
    std::fprintf(stderr, "mc_report: the log holds no ROBOT_MODEL\n");
    return 1;
  }
  {
    std::ofstream p(out + "/torque_peaks.csv");
    p << "joint,peak\n";
    for (size_t j = 0; j < peaks.size(); ++j) p << model->joints[j].name << "," << peaks[j] << "\n";
  }
  size_t worst = 0;
  for (size_t j = 0; j < peaks.size(); ++j)
    if (peaks[j] > peaks[worst]) worst = j;
  const std::vector<std::string> contact_pngs = contacts->write(out), map_pngs = map.write(out);
  std::ofstream(out + "/report.gp") << kPlot;
  const std::string cmd = "cd '" + out + "' && gnuplot report.gp 2> gnuplot.log";
  const bool plotted = std::system(cmd.c_str()) == 0;
  std::ofstream html(out + "/index.html");
  char summary[1536];
  std::snprintf(summary, sizeof(summary),
                "%.1f s recorded, %d plan(s); largest CoM error %.1f mm; largest torque %.0f %% of its limit (%s); "
                "final soles: left (%.3f, %.3f, %.3f), right (%.3f, %.3f, %.3f) m; contacts: %s; %s%s%scontroller: %s",
                final_t, plans, 1e3 * max_error, peaks.empty() ? 0.0 : 100 * peaks[worst],
                peaks.empty() ? "-" : model->joints[worst].name.c_str(), final_left.x(), final_left.y(), final_left.z(),
                final_right.x(), final_right.y(), final_right.z(), contacts->summary().c_str(), map.summary().c_str(),
                map.summary().empty() ? "" : "; ", fell ? "the robot fell; " : "", final_message.c_str());
  html << "<!doctype html><html><head><meta charset=\"utf-8\"><title>mc demo report</title></head><body>\n"
       << "<h1>Stairs climb with the handrail</h1>\n<p>" << summary << "</p>\n";
  if (std::ifstream(out + "/viewer.png").good())  // the demo's screenshot of the viewer at the end
    html << "<p><img src=\"viewer.png\" width=\"1000\"><br>The end of the run in the viewer "
            "(<code>scripts/mc view LOG</code> plays the recording).</p>\n";
  html << "<p>" << contacts->phase_legend() << "</p>\n";
  std::vector<std::string> pngs = {"com_xz.png", "com_t.png"};
  pngs.insert(pngs.end(), map_pngs.begin(), map_pngs.end());
  pngs.insert(pngs.end(), contact_pngs.begin(), contact_pngs.end());
  for (const char* png : {"com_error.png", "torques.png", "torque_peaks.png"}) pngs.push_back(png);
  for (const std::string& png : pngs) html << "<p><img src=\"" << png << "\" width=\"1000\"></p>\n";
  html << "<p>Data: com.csv, plan.csv, steps.csv, contacts.csv, torques.csv, torque_peaks.csv; plots: report.gp, "
          "contacts.gp, phases.gp.</p></body></html>\n";
  std::printf("%s\n", summary);
  if (!plotted) std::fprintf(stderr, "mc_report: gnuplot failed (see %s/gnuplot.log)\n", out.c_str());
  return plotted ? 0 : 1;
}
