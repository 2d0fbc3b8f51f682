// One control period of the plant, paper Eq. 3, integrated by RK4 in C++ with Pinocchio's ABA.
//
//     q_ddot = ABA(q, q_dot, tau_t - Xi(q, q_dot)),   Xi_i = c_i sgn(q_i) + b_i q_dot_i   (Eq. 3, 46)
//
// The same arithmetic, in the same order, as ftc_ros.plant.Plant.advance (numpy): elementwise
// operations without fused multiply-add (-ffp-contract=off), and Pinocchio's own compiled ABA
// instantiation (libpinocchio_default), on a copy of the Python model (joint types, placements,
// inertias, armature and gravity copied exactly, so that ABA sees the same numbers).
// The delivered torques tau_t at the RK4 stage times (Eq. 2) come from Python (one fault model).
// The "serial" engine evaluates the stages by serial_aba.hpp's own ABA instead (one run here, a
// batch several runs per vector in serial_lanes.cpp). A plain C ABI, loaded with ctypes
// (ftc_ros/native/__init__.py).

#include <cmath>
#include <string>
#include <vector>

#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>

#include "serial_aba.hpp"

extern "C" {
int ftc_serial_lanes();
void ftc_serial_advance_lanes(const ftc_native::Chain* chain, int rows, double* x, const double* loads,
                              const double* coulomb, const double* viscous, double h, int m);
}

namespace {

using Vec = Eigen::VectorXd;
using CRef = Eigen::Ref<const Vec>;

struct NativePlant {
  pinocchio::Model model;
  pinocchio::Data data;
  Vec q, v, tau;
  int n = 0;
  bool serial = false;   // stage evaluations by serial_aba_t instead of pinocchio::aba
  std::vector<SerialJoint> joints;   // the serial engine's chain (empty: a joint it cannot take)
  Chain chain{nullptr, 0, {0, 0, 0}};
  SerialWork<double> work1;
};

// serial_lanes.cpp compiled for an instruction set this CPU may lack (build.py's FTC_LANES_ISA)?
inline bool lanes_usable() {
#ifdef FTC_LANES_ISA
  static const bool usable = __builtin_cpu_supports(FTC_LANES_ISA);
  return usable;
#else
  return true;
#endif
}

// d/dt [q, q_dot] for state x = [q, q_dot] (2n) and delivered torque load (n), into out (2n).
inline void derivative(NativePlant& p, const double* x, const double* load, const double* coulomb,
                       const double* viscous, double* out) {
  const int n = p.n;
  if (p.serial) {
    serial_derivative(p.chain, p.work1, x, load, coulomb, viscous, p.tau.data(), out);
    return;
  }
  for (int i = 0; i < n; ++i) {
    p.q[i] = x[i];
    p.v[i] = x[n + i];
  }
  net_torque(n, x, load, coulomb, viscous, p.tau.data());
  const Vec& a = pinocchio::aba<double, 0, pinocchio::JointCollectionDefaultTpl, CRef, CRef, CRef>(
      p.model, p.data, CRef(p.q), CRef(p.v), CRef(p.tau), pinocchio::Convention::LOCAL);
  for (int i = 0; i < n; ++i) {
    out[i] = x[n + i];
    out[n + i] = a[i];
  }
}

// The serial chain of the geometry rows of ftc_plant_new; false when a joint is not revolute.
bool build_serial(std::vector<SerialJoint>& joints, int n, const int* parent, const int* kind, const double* geometry, const double* gravity) {
  joints.assign(n, SerialJoint());
  for (int i = 0; i < n; ++i) {
    const double* g = geometry + 26 * i;
    SerialJoint& j = joints[i];
    if (kind[i] > 2 && kind[i] != 6) return false;
    j.parent = parent[i] - 1;
    j.aligned = kind[i] <= 2 ? kind[i] : -1;
    for (int k = 0; k < 3; ++k) j.axis[k] = kind[i] <= 2 ? (k == kind[i] ? 1.0 : 0.0) : g[k];
    for (int k = 0; k < 9; ++k) j.r0[k] = g[3 + k];
    for (int k = 0; k < 3; ++k) j.p0[k] = g[12 + k];
    const double m = g[15], c[3] = {g[16], g[17], g[18]};
    const double ic[9] = {g[19], g[20], g[22], g[20], g[21], g[23], g[22], g[23], g[24]};   // xx xy yy xz yz zz
    double* in = j.inertia;
    for (int k = 0; k < 36; ++k) in[k] = 0.0;
    const double cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    const double chat[9] = {0, -c[2], c[1], c[2], 0, -c[0], -c[1], c[0], 0};
    for (int a = 0; a < 3; ++a) {
      in[6 * a + a] = m;
      for (int b = 0; b < 3; ++b) {
        in[6 * a + 3 + b] = -m * chat[3 * a + b];        // -m c^
        in[6 * (3 + a) + b] = m * chat[3 * a + b];       //  m c^
        in[6 * (3 + a) + 3 + b] = ic[3 * a + b] + m * ((a == b ? cc : 0.0) - c[a] * c[b]);
      }
    }
    j.armature = g[25];
  }
  return true;
}

}  // namespace

extern "C" {

// A serial model of n joints. Per joint i (0-based): parent[i] (0 = universe, else 1-based
// joint index), kind[i] (0..2: revolute about x, y, z; 3..5: prismatic along x, y, z; 6: revolute
// about an unaligned axis, 7: prismatic along one), and 26 doubles in geometry[26 i ...]:
// axis (3), placement rotation (9, row-major), translation (3), mass (1), lever (3), inertia
// about the centre of mass as Pinocchio's Symmetric3 data (xx, xy, yy, xz, yz, zz; 6),
// armature (1). gravity: 6 doubles (linear, angular). Returns nullptr on an unknown kind.
void* ftc_plant_new(int n, const int* parent, const int* kind, const double* geometry, const double* gravity) {
  auto* p = new NativePlant;
  using namespace pinocchio;
  for (int i = 0; i < n; ++i) {
    const double* g = geometry + 26 * i;
    const Eigen::Vector3d axis(g[0], g[1], g[2]);
    Eigen::Matrix3d rot;
    rot << g[3], g[4], g[5], g[6], g[7], g[8], g[9], g[10], g[11];
    const SE3 placement(rot, Eigen::Vector3d(g[12], g[13], g[14]));
    const std::string name = "joint" + std::to_string(i + 1);
    JointIndex id;
    switch (kind[i]) {
      case 0: id = p->model.addJoint(parent[i], JointModelRX(), placement, name); break;
      case 1: id = p->model.addJoint(parent[i], JointModelRY(), placement, name); break;
      case 2: id = p->model.addJoint(parent[i], JointModelRZ(), placement, name); break;
      case 3: id = p->model.addJoint(parent[i], JointModelPX(), placement, name); break;
      case 4: id = p->model.addJoint(parent[i], JointModelPY(), placement, name); break;
      case 5: id = p->model.addJoint(parent[i], JointModelPZ(), placement, name); break;
      case 6: id = p->model.addJoint(parent[i], JointModelRevoluteUnaligned(axis), placement, name); break;
      case 7: id = p->model.addJoint(parent[i], JointModelPrismaticUnaligned(axis), placement, name); break;
      default: delete p; return nullptr;
    }
    Symmetric3 inertia;
    inertia.data() << g[19], g[20], g[21], g[22], g[23], g[24];
    p->model.inertias[id] = Inertia(g[15], Eigen::Vector3d(g[16], g[17], g[18]), inertia);
    p->model.armature[p->model.idx_vs[id]] = g[25];
  }
  p->model.gravity = Motion(Eigen::Vector3d(gravity[0], gravity[1], gravity[2]),
                            Eigen::Vector3d(gravity[3], gravity[4], gravity[5]));
  p->data = Data(p->model);
  p->n = p->model.nv;
  p->serial = false;
  if (!build_serial(p->joints, n, parent, kind, geometry, gravity)) p->joints.clear();
  p->chain = Chain{p->joints.data(), static_cast<int>(p->joints.size()), {gravity[0], gravity[1], gravity[2]}};
  p->work1.resize(n);
  p->q.setZero(p->n);
  p->v.setZero(p->n);
  p->tau.setZero(p->n);
  return p;
}

void ftc_plant_free(void* plant) { delete static_cast<NativePlant*>(plant); }

// Stage evaluations by serial_aba (on != 0) or pinocchio::aba; returns 1 when the chosen one runs (0:
// serial asked for a model with a joint that is not revolute).
int ftc_plant_use_serial(void* plant, int on) {
  NativePlant& p = *static_cast<NativePlant*>(plant);
  if (on && p.joints.empty()) return 0;
  p.serial = on != 0;
  return 1;
}

// q_ddot of the serial evaluation at (q, v, tau), n each, into qdd (a test compares it with Pinocchio's).
void ftc_serial_aba(void* plant, const double* q, const double* v, const double* tau, double* qdd) {
  NativePlant& p = *static_cast<NativePlant*>(plant);
  serial_aba_t(p.chain, p.work1, q, v, tau, qdd);
}

int ftc_plant_nv(void* plant) { return static_cast<NativePlant*>(plant)->n; }

// x (2n) is advanced in place over m RK4 steps of h; loads is (2m + 1, n) row-major: the delivered
// torque at the stage times t_k + i h / 2. work must hold 10 n doubles.
void ftc_plant_advance(void* plant, double* x, const double* loads, const double* coulomb, const double* viscous,
                       double h, int m, double* work) {
  NativePlant& p = *static_cast<NativePlant*>(plant);
  const int n = p.n;
  rk4(x, n, h, m, work, [&](const double* y, int index, double* out) {
    derivative(p, y, loads + index * n, coulomb, viscous, out);
  });
}

// B states x (B, 2n) row-major, each advanced as by ftc_plant_advance with its own loads (B, 2m + 1, n),
// coulomb (B, n) and viscous (B, n): the runs of a batch, one call (the serial engine several rows at
// once, serial_lanes.cpp, where this CPU has the instructions it was compiled for).
void ftc_plant_advance_batch(void* plant, int rows, double* x, const double* loads, const double* coulomb,
                             const double* viscous, double h, int m, double* work) {
  NativePlant& p = *static_cast<NativePlant*>(plant);
  const int n = p.n;
  if (p.serial && rows > 1 && lanes_usable()) {
    ftc_serial_advance_lanes(&p.chain, rows, x, loads, coulomb, viscous, h, m);
    return;
  }
  for (int r = 0; r < rows; ++r) {
    ftc_plant_advance(plant, x + 2 * n * r, loads + (2 * m + 1) * n * r, coulomb + n * r, viscous + n * r, h, m, work);
  }
}

// How many runs the serial engine steps at once in a batch (1: one by one, this CPU lacks the
// instructions serial_lanes.cpp was compiled for).
int ftc_plant_batch_lanes() { return lanes_usable() ? ftc_serial_lanes() : 1; }

// M(q) (upper triangle mirrored, as RobotModel.inertia) and H(q, q_dot) of each of B states q, qd
// (B, n) into m (B, n, n) and h (B, n): what a law needs per run of a batch, in one call. The same
// Pinocchio functions (crba, nonLinearEffects) as the Python model calls, so the same bits.
void ftc_terms_batch(void* plant, int rows, const double* q, const double* qd, double* m, double* h) {
  NativePlant& p = *static_cast<NativePlant*>(plant);
  const int n = p.n;
  for (int r = 0; r < rows; ++r) {
    for (int i = 0; i < n; ++i) {
      p.q[i] = q[n * r + i];
      p.v[i] = qd[n * r + i];
    }
    pinocchio::crba<double, 0, pinocchio::JointCollectionDefaultTpl, CRef>(p.model, p.data, CRef(p.q),
                                                                           pinocchio::Convention::LOCAL);
    double* out = m + n * n * r;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) out[n * i + j] = i <= j ? p.data.M(i, j) : p.data.M(j, i);
    const Vec& nle = pinocchio::nonLinearEffects<double, 0, pinocchio::JointCollectionDefaultTpl, CRef, CRef>(
        p.model, p.data, CRef(p.q), CRef(p.v));
    for (int i = 0; i < n; ++i) h[n * r + i] = nle[i];
  }
}

// ABA alone, count times at the state x (2n) under load (n): what a period's 4 m evaluations cost at
// the least (ftc-ros bench core prints it beside the period). Returns the last q_ddot[0] (kept live).
double ftc_plant_aba_loop(void* plant, const double* x, const double* load, int count) {
  NativePlant& p = *static_cast<NativePlant*>(plant);
  for (int i = 0; i < p.n; ++i) {
    p.q[i] = x[i];
    p.v[i] = x[p.n + i];
    p.tau[i] = load[i];
  }
  double last = 0.0;
  for (int k = 0; k < count; ++k) {
    p.q[0] = x[0] + 1e-12 * k;  // a new state each call, as in a period
    last = pinocchio::aba<double, 0, pinocchio::JointCollectionDefaultTpl, CRef, CRef, CRef>(
        p.model, p.data, CRef(p.q), CRef(p.v), CRef(p.tau), pinocchio::Convention::LOCAL)[0];
  }
  return last;
}

}  // extern "C"
