// FK + CoM + CoM Jacobian + the four end-effector Jacobians of TORO, a new configuration per call:
//   ours   libmc (one FK pass, subtree CoMs, the CoM Jacobian from them, frame Jacobians)
//   __dart DART 6.12 doing the same with its own API: a Skeleton from its URDF loader,
//          setPositions, getCOM, getCOMLinearJacobian, getWorldJacobian
//   __kdl  orocos-KDL: the same algorithm as ours written with KDL's types (one pass of
//          Segment::pose over the tree, subtree CoMs, CoM Jacobian columns from the joint axes;
//          KDL has no CoM Jacobian of its own), and KDL's TreeJntToJacSolver for the four frames.
// Each peer's CoM is checked against ours at the benchmark's configuration first (1e-9 m).
#include <benchmark/benchmark.h>

#include <dart/dynamics/BodyNode.hpp>
#include <dart/dynamics/Joint.hpp>
#include <dart/dynamics/Skeleton.hpp>
#include <dart/utils/urdf/DartLoader.hpp>
#include <kdl/treejnttojacsolver.hpp>
#include <random>

#include "kdl_tree.hpp"
#include "mc/model/kinematics.hpp"
#include "mc/model/urdf_loader.hpp"

namespace {

const std::string kUrdf = std::string(MC_CONFIG_DIR) + "/robots/toro/toro.urdf";
const char* kEndEffectors[] = {"l_sole", "r_sole", "l_grasp", "r_grasp"};

// The benchmark's configuration: joints uniform in +-0.5 rad, base at the origin.
struct Reference {
  mc::Model model = mc::load_urdf_file(kUrdf);
  mc::Configuration config = mc::Configuration::neutral(model);
  mc::Vec3 com;
  Reference() {
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> u(-0.5, 0.5);
    for (int j = 0; j < model.nq(); ++j) config.q[j] = u(rng);
    mc::Data d(model);
    mc::forward_kinematics(model, d, config);
    mc::center_of_mass(model, d);
    com = d.com;
  }
};

const Reference& reference() {
  static const Reference r;
  return r;
}

void kinematics_fk_com_4jac(benchmark::State& state) {
  const Reference& ref = reference();
  const mc::Model& model = ref.model;
  mc::Data data(model);
  mc::Configuration c = ref.config;
  int frames[4];
  for (int i = 0; i < 4; ++i) frames[i] = model.frame(kEndEffectors[i]);
  mc::Mat6X J[4];
  for (auto& j : J) j.resize(6, model.nv());
  for (auto _ : state) {
    c.q[0] += 1e-9;  // a new configuration every time
    mc::forward_kinematics(model, data, c);
    mc::com_jacobian(model, data);
    for (int i = 0; i < 4; ++i) mc::frame_jacobian(model, data, frames[i], mc::Reference::kWorldAligned, J[i]);
    benchmark::DoNotOptimize(J[3].data());
    benchmark::DoNotOptimize(data.com_jacobian.data());
  }
}

void kinematics_fk_com_4jac__dart(benchmark::State& state) {
  const Reference& ref = reference();
  // links without an <inertial> (sole, grasp and camera frames) are massless, as in the URDF
  // specification; DART's loader would give them 1 kg
  dart::utils::DartLoader loader(dart::utils::DartLoader::Options(
      nullptr, dart::utils::DartLoader::RootJointType::FLOATING, dart::dynamics::Inertia(0.0)));
  const dart::dynamics::SkeletonPtr skel = loader.parseSkeleton(dart::common::Uri::createFromPath(kUrdf));
  if (!skel) return state.SkipWithError("DART cannot load the URDF");
  // our joint order to DART's generalized coordinates (its FreeJoint base first)
  std::vector<size_t> index;
  for (const auto& j : ref.model.joints) index.push_back(skel->getJoint(j.name)->getIndexInSkeleton(0));
  Eigen::VectorXd q = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(skel->getNumDofs()));
  for (size_t j = 0; j < index.size(); ++j) q[static_cast<Eigen::Index>(index[j])] = ref.config.q[j];
  skel->setPositions(q);
  if ((skel->getCOM() - ref.com).norm() > 1e-9) return state.SkipWithError("DART's CoM is not ours");
  dart::dynamics::BodyNode* bodies[4];
  for (int i = 0; i < 4; ++i) bodies[i] = skel->getBodyNode(kEndEffectors[i]);
  const auto first = static_cast<Eigen::Index>(index[0]);
  for (auto _ : state) {
    q[first] += 1e-9;
    skel->setPositions(q);
    benchmark::DoNotOptimize(skel->getCOM().data());
    benchmark::DoNotOptimize(skel->getCOMLinearJacobian().data());
    for (auto* b : bodies) benchmark::DoNotOptimize(skel->getWorldJacobian(b).data());
  }
  state.counters["count_dofs"] = static_cast<double>(skel->getNumDofs());
}

// Our algorithm in KDL's types: segments in depth-first order with their parents.
struct KdlKinematics {
  const KDL::Tree& tree;
  std::vector<const KDL::Segment*> segment;
  std::vector<int> parent, q_nr;
  std::vector<KDL::Frame> X;    // world frames of the segments' tips
  std::vector<double> mass;     // of each segment's subtree
  std::vector<KDL::Vector> mc;  // mass times CoM of each subtree
  KDL::RigidBodyInertia root;   // the root link's
  double total = 0;
  Eigen::Matrix<double, 3, Eigen::Dynamic> J_com;
  KDL::Vector com;

  KdlKinematics(const mc::testing::KdlRobot& robot) : tree(robot.tree), root(robot.root_inertia) {
    add(tree.getRootSegment(), -1, true);
    X.resize(segment.size()), mc.resize(segment.size()), mass.assign(segment.size(), 0.0);
    total = root.getMass();
    for (size_t i = segment.size(); i-- > 0;) {
      mass[i] += segment[i]->getInertia().getMass();
      total += segment[i]->getInertia().getMass();
      if (parent[i] >= 0) mass[static_cast<size_t>(parent[i])] += mass[i];
    }
    J_com.setZero(3, tree.getNrOfJoints());
  }
  void add(KDL::SegmentMap::const_iterator it, int p, bool is_root) {
    int me = -1;  // the root element is the root link, carried by `root`; its children hang at -1
    if (!is_root) {
      me = static_cast<int>(segment.size());
      segment.push_back(&GetTreeElementSegment(it->second));
      parent.push_back(p);
      q_nr.push_back(segment.back()->getJoint().getType() == KDL::Joint::None
                         ? -1
                         : static_cast<int>(GetTreeElementQNr(it->second)));
    }
    for (const auto& child : GetTreeElementChildren(it->second)) add(child, me, false);
  }
  void compute(const KDL::JntArray& q) {
    for (size_t i = 0; i < segment.size(); ++i) {
      const KDL::Frame local = segment[i]->pose(q_nr[i] >= 0 ? q(static_cast<unsigned>(q_nr[i])) : 0.0);
      X[i] = parent[i] >= 0 ? X[static_cast<size_t>(parent[i])] * local : local;
    }
    for (size_t i = 0; i < segment.size(); ++i)
      mc[i] = segment[i]->getInertia().getMass() * (X[i] * segment[i]->getInertia().getCOG());
    for (size_t i = segment.size(); i-- > 0;)
      if (parent[i] >= 0) mc[static_cast<size_t>(parent[i])] += mc[i];
    KDL::Vector sum = root.getMass() * root.getCOG();
    for (size_t i = 0; i < segment.size(); ++i)
      if (parent[i] < 0) sum += mc[i];
    com = sum / total;
    // column of joint j: (m_sub / M) axis x (c_sub - point on the axis), world axes
    for (size_t i = 0; i < segment.size(); ++i) {
      if (q_nr[i] < 0 || mass[i] <= 0) continue;
      const KDL::Frame& base = parent[i] >= 0 ? X[static_cast<size_t>(parent[i])] : KDL::Frame::Identity();
      const KDL::Joint& joint = segment[i]->getJoint();
      const KDL::Vector axis = base.M * joint.JointAxis(), origin = base * joint.JointOrigin();
      const KDL::Vector col = (axis * (mc[i] / mass[i] - origin)) * (mass[i] / total);
      J_com.col(q_nr[i]) << col.x(), col.y(), col.z();
    }
  }
};

void kinematics_fk_com_4jac__kdl(benchmark::State& state) {
  const Reference& ref = reference();
  const auto kdl = mc::testing::kdl_from_urdf_file(kUrdf);
  KdlKinematics kin(kdl);
  KDL::TreeJntToJacSolver jac(kdl.tree);
  KDL::JntArray q(kdl.tree.getNrOfJoints());
  for (int j = 0; j < ref.model.nq(); ++j) q(kdl.q_index.at(ref.model.joints[j].name)) = ref.config.q[j];
  kin.compute(q);
  if ((Eigen::Vector3d(kin.com.x(), kin.com.y(), kin.com.z()) - ref.com).norm() > 1e-9)
    return state.SkipWithError("KDL's CoM is not ours");
  KDL::Jacobian J(kdl.tree.getNrOfJoints());
  const unsigned first = kdl.q_index.at(ref.model.joints[0].name);
  for (auto _ : state) {
    q(first) += 1e-9;
    kin.compute(q);
    benchmark::DoNotOptimize(kin.J_com.data());
    for (const char* ee : kEndEffectors) jac.JntToJac(q, J, ee);
    benchmark::DoNotOptimize(J.data.data());
  }
}

BENCHMARK(kinematics_fk_com_4jac)->Unit(benchmark::kMicrosecond);
BENCHMARK(kinematics_fk_com_4jac__dart)->Unit(benchmark::kMicrosecond);
BENCHMARK(kinematics_fk_com_4jac__kdl)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
