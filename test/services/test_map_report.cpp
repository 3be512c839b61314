// The demo report's map against the truth (services/tools/map_report.hpp): a boundary point on a
// true edge has its distance to it as its error, one outside the face or inside the footprint
// of a box on it counts in full, and one well inside the face (where the view ended) not at all.
#include <gtest/gtest.h>

#include <algorithm>

#include "map_report.hpp"

namespace mc::report {
namespace {

shape_t box(const char* name, double x, double y, double z, double sx, double sy, double sz) {
  shape_t s{};
  s.name = name, s.type = shape_t::BOX;
  s.pose.position[0] = x, s.pose.position[1] = y, s.pose.position[2] = z;
  s.pose.orientation[0] = 1;
  s.size[0] = sx, s.size[1] = sy, s.size[2] = sz;
  return s;
}

// A report of `scene` and a map of the one surface `s`.
MapReport report_of(const scene_t& scene, support_surface_t s) {
  s.num_points = static_cast<int32_t>(s.boundary.size());
  surface_map_t map{};
  map.surfaces = {s};
  map.num_surfaces = 1;
  MapReport r;
  r.on_scene(scene);
  r.on_map(map);
  return r;
}

TEST(MapReport, EdgeErrorsCountPointsOnEdgesAndOutsideTheFaceNotWhereTheViewEnded) {
  scene_t scene{};
  // a tread, top face x [0.25, 0.53], y [-0.5, 0.5] at z = 0.15, and the next step on its far half
  scene.shapes = {box("step_1", 0.39, 0, 0.075, 0.28, 1.0, 0.15), box("step_2", 0.60, 0, 0.15, 0.14, 1.0, 0.30)};
  scene.num_shapes = 2;
  support_surface_t s{};
  s.id = 4, s.centroid[0] = 0.35, s.centroid[1] = -0.2, s.centroid[2] = 0.15, s.normal[2] = 1;
  // 5 mm outside the nose edge x = 0.25; 2 mm inside the y = -0.5 side; 20 mm into step_2's
  // footprint (x > 0.53); and 0.3 m inside the face at y = 0.1, where the image ended
  s.boundary = {{0.245, -0.3, 0.15}, {0.30, -0.498, 0.15}, {0.48, -0.498, 0.15}, {0.55, -0.2, 0.15}, {0.40, 0.1, 0.15}};
  MapReport r = report_of(scene, s);
  std::vector<double> e = r.edge_errors();
  std::sort(e.begin(), e.end());
  ASSERT_EQ(e.size(), 4u);
  EXPECT_NEAR(e[0], 0.002, 1e-9);
  EXPECT_NEAR(e[1], 0.002, 1e-9);
  EXPECT_NEAR(e[2], 0.005, 1e-9);
  EXPECT_NEAR(e[3], 0.020, 1e-9) << "inside step_2's footprint: its riser is the edge";
  EXPECT_NE(r.summary().find("over 4 boundary points on edges"), std::string::npos) << r.summary();
  // only the surfaces a footstep plan used
  EXPECT_TRUE(r.edge_errors(true).empty()) << "no footstep plan yet";
  footstep_plan_t plan{};
  plan.status = footstep_plan_t::OK;
  footstep_t f{};
  f.surface_id = 4;
  f.sole_pose.orientation[0] = 1;
  plan.steps = {f};
  plan.num_steps = 1;
  r.on_footstep_plan(plan);
  EXPECT_EQ(r.edge_errors(true).size(), 4u);
}

TEST(MapReport, AMapSurfaceOnNoTrueFaceHasNoEdgeError) {
  scene_t scene{};
  scene.shapes = {box("step_1", 0.39, 0, 0.075, 0.28, 1.0, 0.15)};
  scene.num_shapes = 1;
  support_surface_t s{};
  s.centroid[0] = 2.0, s.centroid[2] = 0.15, s.normal[2] = 1;
  s.boundary = {{1.9, -0.1, 0.15}, {2.1, -0.1, 0.15}, {2.1, 0.1, 0.15}};
  EXPECT_TRUE(report_of(scene, s).edge_errors().empty());
}

}  // namespace
}  // namespace mc::report
