#include "mc/steps/capability_map.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <fstream>
#include <iomanip>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "mc/collision/collision_checker.hpp"
#include "mc/model/kinematics.hpp"

namespace mc {

std::vector<StepCandidate> CapabilityGrid::candidates() const {
  std::vector<StepCandidate> out;
  const int nx = static_cast<int>(std::floor((x_max - x_min) / resolution + 1e-9)) + 1;
  const int ny = static_cast<int>(std::floor((y_max - y_min) / resolution + 1e-9)) + 1;
  const int nz = static_cast<int>(std::floor((z_max - z_min) / resolution + 1e-9)) + 1;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k)
        for (int h = 0; h < headings; ++h)
          out.push_back({x_min + i * resolution, y_min + j * resolution, z_min + k * resolution,
                         headings > 1 ? -0.5 * heading_span + heading_span * h / (headings - 1) : 0.0});
  return out;
}

std::string CapabilityGrid::check() const {
  std::ostringstream e;
  if (!(resolution > 0.001))
    e << "resolution must be > 1 mm";
  else if (!(x_max >= x_min && y_max >= y_min && z_max >= z_min))
    e << "each range needs max >= min";
  else if (headings < 1 || headings > 360)
    e << "headings must be in [1, 360]";
  else if (!(heading_span >= 0 && heading_span < 6.3))
    e << "heading_span must be in [0, 2 pi)";
  return e.str();
}

std::string CapabilityOptions::key(const std::string& model_hash, const CapabilityGrid& g) const {
  // FNV-1a over everything the verdicts depend on.
  std::ostringstream s;
  s << std::setprecision(17) << model_hash << "|" << stance_sole << "|" << swing_sole << "|" << g.resolution << " "
    << g.x_min << " " << g.x_max << " " << g.y_min << " " << g.y_max << " " << g.z_min << " " << g.z_max << " "
    << g.headings << " " << g.heading_span << "|" << sole_contact.friction << " " << sole_contact.torsional_friction
    << " " << sole_contact.min_normal_force << " " << sole_contact.rect_min.transpose() << " "
    << sole_contact.rect_max.transpose() << " " << static_cast<int>(sole_contact.friction_model) << "|"
    << stance.collision_distance << " " << stance.joint_limit_margin << " " << stance.singularity_margin << " "
    << stance.position_tolerance << " " << stance.stability_tolerance << " " << stance.max_iterations << " "
    << stance.max_restarts << " " << stance.seed;
  s << "|" << stance.force.single_contact_torque_scale;
  s << "|touchdown-lines-along-x-warm-1|union-loaded";  // how the build searches and the stance IK
                                                        // checks a shared stance (CapabilityValidator::validate,
                                                        // build_capability_map)
  for (const auto& j : stance.singular_joints) s << " " << j;
  for (auto l : stance.levels) s << " " << static_cast<int>(l);
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s.str()) h = (h ^ c) * 1099511628211ull;
  std::ostringstream hex;
  hex << std::hex << std::setw(16) << std::setfill('0') << h;
  return hex.str();
}

struct CapabilityValidator::Impl {
  const Model& model;
  CapabilityOptions options;
  Data data;
  CollisionChecker self;
  StanceSolver solver, warm_solver;  // the second without restarts
  ComConfiguration initial;
  // a placement is reachable or not: where the stance lies inside the stable region does not matter
  static CapabilityOptions reachability_only(CapabilityOptions o) {
    o.stance.robustness.iterations = 0;
    return o;
  }
  static StanceOptions without_restarts(StanceOptions o) {
    o.max_restarts = 0;
    return o;
  }
  Impl(const Model& m, CapabilityOptions o)
      : model(m),
        options(reachability_only(std::move(o))),
        data(m),
        self(m, {}, Configuration::neutral(m)),
        solver(m, options.stance),
        warm_solver(m, without_restarts(options.stance)) {
    solver.set_collision_checker(&self);
    warm_solver.set_collision_checker(&self);
    // A standing start between the soles: knees bent as TORO's scenes stand (any robot: joints
    // named like these are bent a little if present).
    Configuration c = Configuration::neutral(m);
    for (const char* side : {"l_", "r_"}) {
      const int hip = m.joint_index(std::string(side) + "hip_pitch"), knee = m.joint_index(std::string(side) + "knee"),
                ankle = m.joint_index(std::string(side) + "ankle_pitch");
      if (hip >= 0 && knee >= 0 && ankle >= 0) c.q[hip] = -0.15, c.q[knee] = 0.3, c.q[ankle] = -0.15;
    }
    forward_kinematics(m, data, c);
    c.base_position.z() = -frame_pose(m, data, m.frame(options.stance_sole)).p.z();
    initial = to_com_configuration(m, data, c);
  }
};

CapabilityValidator::CapabilityValidator(const Model& model, CapabilityOptions options)
    : impl_(std::make_unique<Impl>(model, std::move(options))) {}
CapabilityValidator::~CapabilityValidator() = default;

CandidateVerdict CapabilityValidator::validate(const StepCandidate& c, const CandidateVerdict* neighbour) {
  Impl& m = *impl_;
  if (neighbour && !neighbour->reachable) neighbour = nullptr;
  StanceSolver& solver = neighbour ? m.warm_solver : m.solver;
  Contact stance = m.options.sole_contact, swing = m.options.sole_contact;
  stance.end_effector = m.options.stance_sole;
  stance.pose = Pose();
  swing.end_effector = m.options.swing_sole;
  swing.pose.p = Vec3(c.dx, c.dy, c.dz);
  swing.pose.R = Eigen::AngleAxisd(c.dyaw, Vec3::UnitZ()).toRotationMatrix();
  // Start between the soles, turned half way (or at the neighbour's stance).
  ComConfiguration y0 = m.initial;
  y0.com += Vec3(0.5 * c.dx, 0.5 * c.dy, 0.5 * c.dz);
  const std::vector<Contact> both = {stance, swing}, old_foot = {stance}, new_foot = {swing};
  CandidateVerdict v;
  // The two stances a quasi-static step goes through (the contact planner's [R] -> [L',R] and
  // [L',R] -> [L']): the swing sole on its placement with the stance foot alone holding the
  // robot (touchdown), then the stance foot's sole still placed with the new one holding it.
  const StanceResult touchdown = solver.solve(both, neighbour ? neighbour->over_stance_foot : y0, nullptr, &old_foot);
  v.iterations = touchdown.iterations;
  if (!touchdown.ok()) {
    v.reason = "the CoM over the stance foot: " + touchdown.message;
    return v;
  }
  // From the touchdown stance (or the neighbour's over its new foot), not attracted to it: the
  // CoM has to leave it.
  const StanceResult onto_new_foot =
      solver.solve(both, neighbour ? neighbour->over_new_foot : touchdown.y, nullptr, &new_foot);
  v.iterations += onto_new_foot.iterations;
  if (!onto_new_foot.ok()) {
    v.reason = "the CoM over the new foot: " + onto_new_foot.message;
    return v;
  }
  v.reachable = true;
  v.over_stance_foot = touchdown.y;
  v.over_new_foot = onto_new_foot.y;
  return v;
}

namespace {

// The index of `c` among grid.candidates(), or -1 when it is not exactly one of them.
long grid_index(const CapabilityGrid& g, const std::vector<StepCandidate>& all, const StepCandidate& c) {
  // the counts of candidates()
  const long ny = static_cast<long>(std::floor((g.y_max - g.y_min) / g.resolution + 1e-9)) + 1,
             nz = static_cast<long>(std::floor((g.z_max - g.z_min) / g.resolution + 1e-9)) + 1;
  const long i = std::lround((c.dx - g.x_min) / g.resolution), j = std::lround((c.dy - g.y_min) / g.resolution),
             k = std::lround((c.dz - g.z_min) / g.resolution);
  const long h = g.headings > 1 ? std::lround((c.dyaw + 0.5 * g.heading_span) / g.heading_span * (g.headings - 1)) : 0;
  const long at = ((i * ny + j) * nz + k) * g.headings + h;
  if (i < 0 || j < 0 || k < 0 || h < 0 || j >= ny || k >= nz || h >= g.headings || at >= static_cast<long>(all.size()))
    return -1;
  const StepCandidate& a = all[static_cast<size_t>(at)];
  return a.dx == c.dx && a.dy == c.dy && a.dz == c.dz && a.dyaw == c.dyaw ? at : -1;
}

}  // namespace

void CapabilityMap::save(const std::string& path) const {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write the capability map to " + path);
  // A map of the grid's own candidates (every built one) is one bit per candidate, in hex; any
  // other (a test's step set) lists its candidates.
  const std::vector<StepCandidate> all = grid.check().empty() ? grid.candidates() : std::vector<StepCandidate>{};
  std::vector<bool> bits(all.size(), false);
  bool on_grid = !all.empty();
  for (size_t n = 0; n < reachable.size() && on_grid; ++n) {
    const long at = grid_index(grid, all, reachable[n]);
    on_grid = at >= 0;
    if (on_grid) bits[static_cast<size_t>(at)] = true;
  }
  out << "mc_capability_map 3\n"
      << key << " " << model_hash << " " << build_seconds << " " << threads << "\n"
      << std::setprecision(17) << grid.resolution << " " << grid.x_min << " " << grid.x_max << " " << grid.y_min << " "
      << grid.y_max << " " << grid.z_min << " " << grid.z_max << " " << grid.headings << " " << grid.heading_span
      << "\n"
      << validated << " " << reachable.size() << " " << (on_grid ? "bits" : "list") << "\n";
  if (on_grid) {
    static const char* hex = "0123456789abcdef";
    for (size_t n = 0; n < bits.size(); n += 256) {  // 64 hex digits a line
      std::string line;
      for (size_t d = n; d < std::min(bits.size(), n + 256); d += 4) {
        int v = 0;
        for (size_t b = 0; b < 4; ++b) v = v << 1 | (d + b < bits.size() && bits[d + b] ? 1 : 0);
        line += hex[v];
      }
      out << line << "\n";
    }
  } else {
    for (const StepCandidate& c : reachable) out << c.dx << " " << c.dy << " " << c.dz << " " << c.dyaw << "\n";
  }
  if (!out) throw std::runtime_error("failed to write the capability map to " + path);
}

CapabilityMap CapabilityMap::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open the capability map " + path);
  auto fail = [&](int line, const std::string& what) {
    return std::runtime_error(path + ":" + std::to_string(line) + ": " + what);
  };
  std::string magic;
  int version = 0;
  if (!(in >> magic >> version) || magic != "mc_capability_map" || version < 1 || version > 3)
    throw fail(1, "not a capability map (version 1, 2 or 3)");
  CapabilityMap m;
  CapabilityGrid& g = m.grid;
  size_t count = 0;
  if (!(in >> m.key >> m.model_hash)) throw fail(2, "no key and model hash");
  if (version >= 2 && !(in >> m.build_seconds >> m.threads)) throw fail(2, "no build time and threads");
  if (!(in >> g.resolution >> g.x_min >> g.x_max >> g.y_min >> g.y_max >> g.z_min >> g.z_max >> g.headings >>
        g.heading_span))
    throw fail(3, "a broken grid line");
  if (const std::string err = g.check(); !err.empty()) throw fail(3, err);
  std::string format = "list";
  if (!(in >> m.validated >> count) || count > 10000000 || (version >= 3 && !(in >> format)) ||
      (format != "list" && format != "bits"))
    throw fail(4, "a broken count line");
  if (format == "bits") {
    const std::vector<StepCandidate> all = g.candidates();
    std::string line;
    size_t n = 0;
    for (int row = 5; n < all.size(); ++row) {
      if (!(in >> line))
        throw fail(row, "the bits end before the grid's " + std::to_string(all.size()) + " candidates");
      for (char ch : line) {
        const int v = ch >= '0' && ch <= '9' ? ch - '0' : ch >= 'a' && ch <= 'f' ? ch - 'a' + 10 : -1;
        if (v < 0) throw fail(row, std::string("not a hex digit: '") + ch + "'");
        for (int b = 3; b >= 0; --b, ++n)
          if (v >> b & 1) {
            if (n >= all.size()) throw fail(row, "a bit beyond the grid's candidates");
            m.reachable.push_back(all[n]);
          }
      }
    }
    if (m.reachable.size() != count)
      throw fail(4, std::to_string(m.reachable.size()) + " bits set, not the " + std::to_string(count) + " counted");
    return m;
  }
  m.reachable.resize(count);
  for (size_t i = 0; i < count; ++i) {
    StepCandidate& c = m.reachable[i];
    if (!(in >> c.dx >> c.dy >> c.dz >> c.dyaw) || !std::isfinite(c.dx + c.dy + c.dz + c.dyaw))
      throw fail(static_cast<int>(5 + i), "a broken candidate");
  }
  return m;
}

CapabilityMap build_capability_map(const Model& model, const std::string& model_hash, const CapabilityOptions& options,
                                   const CapabilityGrid& grid, int threads, size_t line_stride) {
  if (const std::string err = grid.check(); !err.empty()) throw std::invalid_argument("capability grid: " + err);
  if (line_stride < 1) throw std::invalid_argument("capability map: line_stride must be >= 1");
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<StepCandidate> all = grid.candidates();
  // candidates() orders x outermost: line `l` (a y, z and heading) holds all[i * lines + l].
  const size_t nx = static_cast<size_t>(std::floor((grid.x_max - grid.x_min) / grid.resolution + 1e-9)) + 1;
  const size_t lines = all.size() / nx;
  size_t start = 0;  // the x nearest dx = 0
  for (size_t i = 1; i < nx; ++i)
    if (std::fabs(all[i * lines].dx) < std::fabs(all[start * lines].dx)) start = i;
  std::vector<char> ok(all.size(), 0);
  std::atomic<size_t> next{0};
  std::mutex mu;
  std::exception_ptr failure;
  auto work = [&] {
    try {
      CapabilityValidator v(model, options);
      for (size_t l = line_stride * next++; l < lines; l = line_stride * next++) {
        const CandidateVerdict first = v.validate(all[start * lines + l]);
        ok[start * lines + l] = first.reachable;
        for (int dir : {1, -1}) {
          CandidateVerdict last = first;  // the last reachable one on this side
          for (long i = static_cast<long>(start) + dir; i >= 0 && i < static_cast<long>(nx); i += dir) {
            const size_t at = static_cast<size_t>(i) * lines + l;
            CandidateVerdict verdict = v.validate(all[at], &last);
            ok[at] = verdict.reachable;
            if (verdict.reachable) last = std::move(verdict);
          }
        }
      }
    } catch (...) {  // a frame the model lacks: every thread stops, the first failure is rethrown
      std::lock_guard<std::mutex> l(mu);
      if (!failure) failure = std::current_exception();
      next = lines;
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::max(1, threads); ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  CapabilityMap m;
  m.key = options.key(model_hash, grid);
  m.model_hash = model_hash;
  m.grid = grid;
  m.validated = static_cast<int64_t>(nx * ((lines + line_stride - 1) / line_stride));
  m.threads = std::max(1, threads);
  m.build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (size_t i = 0; i < all.size(); ++i)
    if (ok[i]) m.reachable.push_back(all[i]);
  return m;
}

}  // namespace mc
