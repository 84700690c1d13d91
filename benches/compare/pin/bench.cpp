// Pinocchio C++ micro-benchmark (median ns/call) + cross-check against fixtures/<robot>.json.
// Usage: bench [--floating-base] <label> <out.json> fixtures/<robot>.json...
//        (env BENCH_ITERS, default 100000)
// A fixture's URDF is read from ../urdf/ beside it, or with --floating-base from urdf/ beside it
// (tests/fixtures/<robot>_floating.json and tests/fixtures/urdf/) and built on a
// JointModelFreeFlyer, its states drawn with a unit quaternion.
// Adapted for rbd's benches/compare from the project's Pinocchio recipe: adds `dJv_frame`
// (J̇q̇ as the classical frame acceleration at a = 0, the quantity rbd's `jdot_qdot` returns)
// next to `dJ_frame` (the full 6 x n J̇ matrix), and `com_jacobian` (jacobianCenterOfMass: the
// subtree centres of mass and the CoM Jacobian), `ccrba` (A_g, and h_g = A_g v, which ccrba
// always computes), `regressor` (computeJointTorqueRegressor), `rnea_derivatives`
// (computeRNEADerivatives) and `aba_derivatives` (computeABADerivatives). Everything else is
// unchanged.
#include <pinocchio/parsers/urdf.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/aba-derivatives.hpp>
#include <pinocchio/algorithm/rnea-derivatives.hpp>
#include <pinocchio/algorithm/center-of-mass.hpp>
#include <pinocchio/algorithm/centroidal.hpp>
#include <pinocchio/algorithm/regressor.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/energy.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <Eigen/SVD>
#include <boost/json/src.hpp>  // header-only Boost.JSON, only to read the fixtures

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace pin = pinocchio;
namespace json = boost::json;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using Matrix6x = pin::Data::Matrix6x;
const auto LWA = pin::LOCAL_WORLD_ALIGNED;

static int ITERS = 100000;
static const int REPS = 5, NSTATES = 1000;

template <class T> inline void escape(const T &x) { asm volatile("" : : "g"(&x) : "memory"); }

VectorXd vec(const json::value &j) {
  const auto &a = j.as_array();
  VectorXd v(a.size());
  for (size_t i = 0; i < a.size(); ++i) v[i] = a[i].to_number<double>();
  return v;
}
MatrixXd mat(const json::value &j) {
  const auto &a = j.as_array();
  MatrixXd m(a.size(), a[0].as_array().size());
  for (size_t r = 0; r < a.size(); ++r) m.row(r) = vec(a[r]).transpose();
  return m;
}

// one external force per joint (fext[0], the universe's, zero), in the joint frames
struct State { VectorXd q, v, a, tau; pin::container::aligned_vector<pin::Force> fext; };

// Moore-Penrose pseudo-inverse via JacobiSVD, no allocation once sizes are fixed.
struct Pinv {
  Eigen::JacobiSVD<MatrixXd> svd;
  VectorXd sinv;
  MatrixXd tmp, Ap;
  Pinv(int r, int c) : svd(r, c, Eigen::ComputeThinU | Eigen::ComputeThinV), sinv(std::min(r, c)),
                       tmp(c, std::min(r, c)), Ap(c, r) {}
  template <class M> const MatrixXd &operator()(const Eigen::MatrixBase<M> &A) {
    svd.compute(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const VectorXd &s = svd.singularValues();
    for (int i = 0; i < s.size(); ++i) sinv[i] = s[i] > 1e-10 * s[0] ? 1.0 / s[i] : 0.0;
    tmp.noalias() = svd.matrixV() * sinv.asDiagonal();
    Ap.noalias() = tmp * svd.matrixU().transpose();
    return Ap;
  }
};

// max |C++ - Python fixture| over all samples and quantities
double check(const pin::Model &m, pin::FrameIndex fid, const json::value &fx) {
  pin::Data d(m);
  const int nv = m.nv;
  double err = 0;
  auto upd = [&](const auto &a, const auto &b) { err = std::max(err, (a - b).cwiseAbs().maxCoeff()); };
  for (const auto &s : fx.at("samples").as_array()) {
    VectorXd q = vec(s.at("q")), v = vec(s.at("v")), a = vec(s.at("a")), tt = vec(s.at("tau_test"));
    upd(pin::rnea(m, d, q, v, a), vec(s.at("tau")));
    pin::crba(m, d, q);
    d.M.triangularView<Eigen::StrictlyLower>() = d.M.transpose().triangularView<Eigen::StrictlyLower>();
    upd(d.M, mat(s.at("M")));
    upd(pin::nonLinearEffects(m, d, q, v), vec(s.at("nle")));
    upd(pin::computeGeneralizedGravity(m, d, q), vec(s.at("g")));
    upd(pin::aba(m, d, q, v, tt), vec(s.at("ddq_aba")));
    err = std::max(err, std::abs(pin::computeKineticEnergy(m, d, q, v) - s.at("kinetic_energy").to_number<double>()));
    pin::forwardKinematics(m, d, q);
    const pin::SE3 &oMf = pin::updateFramePlacement(m, d, fid);
    upd(oMf.rotation(), mat(s.at("ee_rotation")));
    upd(oMf.translation(), vec(s.at("ee_translation")));
    Matrix6x J = Matrix6x::Zero(6, nv);
    pin::computeJointJacobians(m, d, q);
    pin::getFrameJacobian(m, d, fid, LWA, J);
    upd(J, mat(s.at("J_lwa")));
    J.setZero();
    pin::getFrameJacobian(m, d, fid, pin::WORLD, J);
    upd(J, mat(s.at("J_world")));
    J.setZero();
    pin::computeJointJacobiansTimeVariation(m, d, q, v);
    pin::getFrameJacobianTimeVariation(m, d, fid, LWA, J);
    upd(J, mat(s.at("dJ_lwa")));
    pin::forwardKinematics(m, d, q, v, VectorXd::Zero(nv));
    upd(pin::getFrameClassicalAcceleration(m, d, fid, LWA).toVector(), vec(s.at("dJv_lwa")));
  }
  return err;
}

// median over REPS of (ITERS calls of f(state)) / ITERS, after a warm-up
template <class F> std::vector<double> time_ns(const std::vector<State> &S, F &&f) {
  int k = 0;
  auto run = [&](int n) {
    for (int i = 0; i < n; ++i) { f(S[k]); k = (k + 1 == NSTATES) ? 0 : k + 1; }
  };
  run(ITERS / 10);
  std::vector<double> t;
  for (int r = 0; r < REPS; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    run(ITERS);
    auto t1 = std::chrono::steady_clock::now();
    t.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / ITERS);
  }
  return t;
}

int main(int argc, char **argv) {
  const bool floating = argc > 1 && std::string(argv[1]) == "--floating-base";
  if (floating) { --argc; ++argv; }
  if (argc < 4) {
    std::cerr << "usage: bench [--floating-base] <label> <out.json> <fixture.json>...\n";
    return 2;
  }
  if (const char *e = std::getenv("BENCH_ITERS")) ITERS = std::atoi(e);
  const std::vector<std::string> algs = {"fk_pos", "rnea", "crba", "nle", "gravity", "aba",
                                         "rnea_fext", "aba_fext", "jac_frame", "dJ_frame",
                                         "dJv_frame", "pinv_svd", "ctrl_step", "minv",
                                         "com_jacobian", "ccrba", "regressor",
                                         "rnea_derivatives", "aba_derivatives"};
  json::object out{{"label", argv[1]}, {"iters", ITERS}, {"reps", REPS}, {"nstates", NSTATES}};
  json::object robots;
  bool ok = true;
  std::printf("%-10s %-9s", argv[1], "robot");
  for (auto &a : algs) std::printf(" %9s", a.c_str());
  std::printf("  check\n");
  for (int ai = 3; ai < argc; ++ai) {
    std::ifstream fin(argv[ai]);
    std::stringstream ss;
    ss << fin.rdbuf();
    json::value fx = json::parse(ss.str());
    std::string path(argv[ai]);
    std::string dir = path.substr(0, path.find_last_of('/') + 1);
    pin::Model m;
    const std::string urdf = std::string(fx.at("urdf").as_string());
    if (floating)
      pin::urdf::buildModel(dir + "urdf/" + urdf, pin::JointModelFreeFlyer(), m);
    else
      pin::urdf::buildModel(dir + "../urdf/" + urdf, m);
    m.gravity.linear(vec(fx.at("gravity")));
    const std::string name(fx.at("robot").as_string()), frame(fx.at("ee_frame").as_string());
    const pin::FrameIndex fid = m.getFrameId(frame);
    const int nq = m.nq, nv = m.nv, rows = nv < 6 ? 2 : 6;  // planar3: 2 x n (x, y) task Jacobian
    const double err = check(m, fid, fx);
    ok = ok && err < 1e-9;

    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<State> S(NSTATES);
    for (auto &s : S) {
      s.q.resize(nq); s.v.resize(nv); s.a.resize(nv); s.tau.resize(nv);
      for (int i = 0; i < nq; ++i) {
        double lo = m.lowerPositionLimit[i], hi = m.upperPositionLimit[i];
        if (!(std::abs(lo) < 1e10 && std::abs(hi) < 1e10)) { lo = -M_PI; hi = M_PI; }
        s.q[i] = lo + (hi - lo) * u(rng);
      }
      if (floating) {  // the free flyer: position in [-1, 1]^3, a unit quaternion
        for (int i = 0; i < 3; ++i) s.q[i] = -1 + 2 * u(rng);
        Eigen::Vector4d quat;
        for (int i = 0; i < 4; ++i) quat[i] = -1 + 2 * u(rng);
        s.q.segment<4>(3) = quat.normalized();
      }
      for (int i = 0; i < nv; ++i) {
        s.v[i] = -2 + 4 * u(rng); s.a[i] = -2 + 4 * u(rng); s.tau[i] = -10 + 20 * u(rng);
      }
      s.fext.assign(m.njoints, pin::Force::Zero());
      for (int j = 1; j < m.njoints; ++j) {
        Eigen::Matrix<double, 6, 1> f;
        for (int i = 0; i < 6; ++i) f[i] = -20 + 40 * u(rng);
        s.fext[j] = pin::Force(f);
      }
    }
    pin::Data d(m);
    Matrix6x J = Matrix6x::Zero(6, nv);
    const VectorXd zero = VectorXd::Zero(nv);
    std::vector<MatrixXd> Js;  // precomputed task Jacobians for the pinv-only timing
    for (auto &s : S) {
      pin::computeJointJacobians(m, d, s.q);
      pin::getFrameJacobian(m, d, fid, LWA, J);
      Js.push_back(J.topRows(rows));
    }
    Pinv pinv(rows, nv);
    pin::Motion acc;
    json::object ns, ns_all;
    auto bench = [&](const std::string &alg, auto &&f) {
      auto t = time_ns(S, f);
      json::array ja(t.begin(), t.end());
      std::sort(t.begin(), t.end());
      ns[alg] = t[REPS / 2];
      ns_all[alg] = ja;
    };
    bench("fk_pos", [&](const State &s) { pin::forwardKinematics(m, d, s.q); escape(d.oMi); });
    bench("rnea", [&](const State &s) { escape(pin::rnea(m, d, s.q, s.v, s.a)); });
    bench("crba", [&](const State &s) { escape(pin::crba(m, d, s.q)); });  // upper triangle only
    bench("nle", [&](const State &s) { escape(pin::nonLinearEffects(m, d, s.q, s.v)); });
    bench("gravity", [&](const State &s) { escape(pin::computeGeneralizedGravity(m, d, s.q)); });
    bench("aba", [&](const State &s) { escape(pin::aba(m, d, s.q, s.v, s.tau)); });
    bench("minv", [&](const State &s) {  // with the lower triangle filled, as rbd's minverse
      pin::computeMinverse(m, d, s.q);
      d.Minv.triangularView<Eigen::StrictlyLower>() = d.Minv.transpose().triangularView<Eigen::StrictlyLower>();
      escape(d.Minv);
    });
    bench("rnea_fext", [&](const State &s) { escape(pin::rnea(m, d, s.q, s.v, s.a, s.fext)); });
    bench("aba_fext", [&](const State &s) { escape(pin::aba(m, d, s.q, s.v, s.tau, s.fext)); });
    bench("jac_frame", [&](const State &s) {
      pin::computeJointJacobians(m, d, s.q);
      pin::getFrameJacobian(m, d, fid, LWA, J);
      escape(J);
    });
    bench("dJ_frame", [&](const State &s) {
      pin::computeJointJacobiansTimeVariation(m, d, s.q, s.v);
      pin::getFrameJacobianTimeVariation(m, d, fid, LWA, J);
      escape(J);
    });
    bench("dJv_frame", [&](const State &s) {  // J̇q̇ only: forwardKinematics(q, v, 0) + classical acc.
      pin::forwardKinematics(m, d, s.q, s.v, zero);
      acc = pin::getFrameClassicalAcceleration(m, d, fid, LWA);
      escape(acc);
    });
    int kj = 0;
    bench("pinv_svd", [&](const State &) {
      escape(pinv(Js[kj]));
      kj = (kj + 1 == NSTATES) ? 0 : kj + 1;
    });
    bench("ctrl_step", [&](const State &s) {
      pin::crba(m, d, s.q);
      d.M.triangularView<Eigen::StrictlyLower>() = d.M.transpose().triangularView<Eigen::StrictlyLower>();
      pin::nonLinearEffects(m, d, s.q, s.v);
      pin::computeJointJacobians(m, d, s.q);
      pin::getFrameJacobian(m, d, fid, LWA, J);
      pin::forwardKinematics(m, d, s.q, s.v, zero);
      acc = pin::getFrameClassicalAcceleration(m, d, fid, LWA);  // = dJ v (a = 0)
      escape(pinv(J.topRows(rows)));
      escape(d.M); escape(d.nle); escape(acc);
    });
    bench("com_jacobian", [&](const State &s) { escape(pin::jacobianCenterOfMass(m, d, s.q)); });
    bench("ccrba", [&](const State &s) { escape(pin::ccrba(m, d, s.q, s.v)); });
    bench("regressor", [&](const State &s) {
      escape(pin::computeJointTorqueRegressor(m, d, s.q, s.v, s.a));
    });
    // ∂τ/∂q, ∂τ/∂v and M (upper triangle: Pinocchio's dtau_da); ∂q̈/∂q, ∂q̈/∂v, q̈ and M⁻¹
    bench("rnea_derivatives", [&](const State &s) {
      pin::computeRNEADerivatives(m, d, s.q, s.v, s.a);
      escape(d.dtau_dq); escape(d.dtau_dv); escape(d.M);
    });
    bench("aba_derivatives", [&](const State &s) {
      pin::computeABADerivatives(m, d, s.q, s.v, s.tau);
      escape(d.ddq_dq); escape(d.ddq_dv); escape(d.Minv); escape(d.ddq);
    });
    std::printf("%-10s %-9s", argv[1], name.c_str());
    for (auto &a : algs) std::printf(" %9.1f", ns[a].as_double());
    std::printf("  %.1e\n", err);
    std::fflush(stdout);
    robots[name] = json::object{{"nv", nv}, {"ee_frame", frame}, {"task_rows", rows},
                                {"check_max_abs_err", err}, {"median_ns", ns}, {"all_reps_ns", ns_all}};
  }
  out["robots"] = robots;
  std::ofstream(argv[2]) << json::serialize(out) << "\n";
  if (!ok) std::cerr << "WARNING: C++ results differ from the Python fixtures by > 1e-9\n";
  return ok ? 0 : 1;
}
