// One control period of the plant, paper Eq. 3, integrated by RK4 in C++ with Pinocchio's ABA.
//
//     q_ddot = ABA(q, q_dot, tau_t - Xi(q, q_dot)),   Xi_i = c_i sgn(q_i) + b_i q_dot_i   (Eq. 3, 46)
//
// The same arithmetic, in the same order, as ftc_ros.plant.Plant.advance (numpy): elementwise
// operations without fused multiply-add (-ffp-contract=off), and Pinocchio's own compiled ABA
// instantiation (libpinocchio_default), on a copy of the Python model (joint types, placements,
// inertias, armature and gravity copied exactly, so that ABA sees the same numbers).
// The delivered torques tau_t at the RK4 stage times (Eq. 2) come from Python (one fault model).
// A plain C ABI, loaded with ctypes (ftc_ros/native/__init__.py).

#include <cmath>
#include <string>
#include <vector>

#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>

namespace {

using Vec = Eigen::VectorXd;
using CRef = Eigen::Ref<const Vec>;

// Featherstone's articulated-body algorithm for a tree of revolute joints, written out with 3x3 and
// 6x6 arithmetic (no joint-model dispatch): the "serial" stage evaluation. Pinocchio's conventions:
// spatial vectors [linear; angular] in each joint's frame, liMi = placement * Rot(axis, q), the base
// accelerated by -gravity. The same dynamics as pinocchio::aba, in another order of operations (so
// equal to it within round-off, not bit for bit; test/test_native.py bounds the difference).
struct SerialJoint {
  int parent = -1;                 // 0-based, -1: the base
  int aligned = -1;                // 0..2: revolute about x, y, z; -1: about an unaligned axis
  double axis[3] = {0, 0, 0};
  double r0[9], p0[3];             // the joint's placement in its parent's frame (row-major rotation)
  double inertia[36];              // the body's spatial inertia about the joint's origin, [lin; ang]
  double armature = 0.0;
};

struct Serial {
  std::vector<SerialJoint> joints;
  double gravity[3] = {0, 0, 0};
  std::vector<double> r, v, c, ia, pa, u6, d, u, a;   // work, per joint
};

struct NativePlant {
  pinocchio::Model model;
  pinocchio::Data data;
  Vec q, v, tau;
  int n = 0;
  bool serial = false;   // stage evaluations by serial_aba instead of pinocchio::aba
  Serial chain;
};

inline void cross3(const double* a, const double* b, double* out) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

// out = R^T x
inline void rt_mul(const double* r, const double* x, double* out) {
  for (int i = 0; i < 3; ++i) out[i] = r[i] * x[0] + r[3 + i] * x[1] + r[6 + i] * x[2];
}

// out = R x
inline void r_mul(const double* r, const double* x, double* out) {
  for (int i = 0; i < 3; ++i) out[i] = r[3 * i] * x[0] + r[3 * i + 1] * x[1] + r[3 * i + 2] * x[2];
}

// A motion of the parent's frame in the child's (M = (r, p) places the child in the parent).
inline void motion_act_inv(const double* r, const double* p, const double* m, double* out) {
  double t[3], lin[3];
  cross3(p, m + 3, t);
  for (int k = 0; k < 3; ++k) lin[k] = m[k] - t[k];
  rt_mul(r, lin, out);
  rt_mul(r, m + 3, out + 3);
}

// out = R X R^T (3x3, row-major).
inline void rotate_sandwich(const double* r, const double* x, double* out) {
  double t[9];
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) t[3 * a + b] = r[3 * a] * x[b] + r[3 * a + 1] * x[3 + b] + r[3 * a + 2] * x[6 + b];
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) out[3 * a + b] = t[3 * a] * r[3 * b] + t[3 * a + 1] * r[3 * b + 1] + t[3 * a + 2] * r[3 * b + 2];
}

// out = X p^ (3x3): row a of X crossed... (X p^)_{ab} = sum_k X_ak p^_kb.
inline void times_skew(const double* x, const double* p, double* out) {
  for (int a = 0; a < 3; ++a) {
    const double* row = x + 3 * a;
    out[3 * a + 0] = row[1] * p[2] - row[2] * p[1];
    out[3 * a + 1] = row[2] * p[0] - row[0] * p[2];
    out[3 * a + 2] = row[0] * p[1] - row[1] * p[0];
  }
}

// out = p^ X (3x3): each column of X crossed by p.
inline void skew_times(const double* p, const double* x, double* out) {
  for (int b = 0; b < 3; ++b) {
    const double col[3] = {x[b], x[3 + b], x[6 + b]};
    double pc[3];
    cross3(p, col, pc);
    for (int a = 0; a < 3; ++a) out[3 * a + b] = pc[a];
  }
}

// Rotation about joint's axis by q, row-major.
inline void joint_rotation(const SerialJoint& j, double q, double* out) {
  double s, c;
  sincos(q, &s, &c);   // glibc: both at once, the values of sin and cos
  if (j.aligned >= 0) {
    const int a = j.aligned, b = (a + 1) % 3, e = (a + 2) % 3;
    for (int k = 0; k < 9; ++k) out[k] = 0.0;
    out[3 * a + a] = 1.0;
    out[3 * b + b] = c;
    out[3 * b + e] = -s;
    out[3 * e + b] = s;
    out[3 * e + e] = c;
    return;
  }
  const double* x = j.axis;
  const double t = 1.0 - c;
  out[0] = c + t * x[0] * x[0];        out[1] = t * x[0] * x[1] - s * x[2]; out[2] = t * x[0] * x[2] + s * x[1];
  out[3] = t * x[0] * x[1] + s * x[2]; out[4] = c + t * x[1] * x[1];        out[5] = t * x[1] * x[2] - s * x[0];
  out[6] = t * x[0] * x[2] - s * x[1]; out[7] = t * x[1] * x[2] + s * x[0]; out[8] = c + t * x[2] * x[2];
}

// q_ddot of the chain at (q, v) under tau (n each), into qdd.
void serial_aba(Serial& s, const double* q, const double* qd, const double* tau, double* qdd) {
  const int n = static_cast<int>(s.joints.size());
  double* r = s.r.data();
  for (int i = 0; i < n; ++i) {   // pass 1: placements, velocities, bias accelerations and forces
    const SerialJoint& j = s.joints[i];
    double rj[9];
    joint_rotation(j, q[i], rj);
    double* ri = r + 9 * i;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) ri[3 * a + b] = j.r0[3 * a] * rj[b] + j.r0[3 * a + 1] * rj[3 + b] + j.r0[3 * a + 2] * rj[6 + b];
    double* vi = s.v.data() + 6 * i;
    if (j.parent >= 0) {
      motion_act_inv(ri, j.p0, s.v.data() + 6 * j.parent, vi);
    } else {
      for (int k = 0; k < 6; ++k) vi[k] = 0.0;
    }
    double sq[3] = {j.axis[0] * qd[i], j.axis[1] * qd[i], j.axis[2] * qd[i]};
    for (int k = 0; k < 3; ++k) vi[3 + k] += sq[k];
    double* ci = s.c.data() + 6 * i;
    cross3(vi, sq, ci);
    cross3(vi + 3, sq, ci + 3);
    double* ia = s.ia.data() + 36 * i;
    for (int k = 0; k < 36; ++k) ia[k] = j.inertia[k];
    double h[6];   // momentum I v, then the bias force v x* (I v)
    for (int a = 0; a < 6; ++a) {
      h[a] = 0.0;
      for (int b = 0; b < 6; ++b) h[a] += j.inertia[6 * a + b] * vi[b];
    }
    double* pa = s.pa.data() + 6 * i;
    double t1[3], t2[3];
    cross3(vi + 3, h, pa);
    cross3(vi + 3, h + 3, t1);
    cross3(vi, h, t2);
    for (int k = 0; k < 3; ++k) pa[3 + k] = t1[k] + t2[k];
  }
  for (int i = n - 1; i >= 0; --i) {   // pass 2: articulated inertias and bias forces, to the base
    const SerialJoint& j = s.joints[i];
    double* ia = s.ia.data() + 36 * i;
    double* pa = s.pa.data() + 6 * i;
    double* ui = s.u6.data() + 6 * i;
    for (int a = 0; a < 6; ++a) ui[a] = ia[6 * a + 3] * j.axis[0] + ia[6 * a + 4] * j.axis[1] + ia[6 * a + 5] * j.axis[2];
    s.d[i] = j.axis[0] * ui[3] + j.axis[1] * ui[4] + j.axis[2] * ui[5] + j.armature;
    s.u[i] = tau[i] - (j.axis[0] * pa[3] + j.axis[1] * pa[4] + j.axis[2] * pa[5]);
    if (j.parent < 0) continue;
    const double dinv = 1.0 / s.d[i];
    double art[36], pf[6];
    for (int a = 0; a < 6; ++a)
      for (int b = 0; b < 6; ++b) art[6 * a + b] = ia[6 * a + b] - ui[a] * ui[b] * dinv;
    const double* ci = s.c.data() + 6 * i;
    for (int a = 0; a < 6; ++a) {
      pf[a] = pa[a] + ui[a] * (s.u[i] * dinv);
      for (int b = 0; b < 6; ++b) pf[a] += art[6 * a + b] * ci[b];
    }
    // to the parent's frame: X = [[R, 0], [P R, R]] (forces, P = p^), IA_p += X art X^T, pA_p += X pf;
    // with art = [[A, B], [B^T, C]] and A' = R A R^T (B', C' alike) the blocks of X art X^T are
    // [[A', B' - A' P], [P A' + B'^T, C' + P B' - B'^T P - P A' P]].
    const double* ri = r + 9 * i;
    double blk[3][9], rot[3][9];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        blk[0][3 * a + b] = art[6 * a + b];
        blk[1][3 * a + b] = art[6 * a + 3 + b];
        blk[2][3 * a + b] = art[6 * (3 + a) + 3 + b];
      }
    for (int k = 0; k < 3; ++k) rotate_sandwich(ri, blk[k], rot[k]);
    const double *ap = rot[0], *bp = rot[1], *cp = rot[2];
    double ap_p[9], p_ap_p[9], p_bp[9], btp_p[9], bpt[9];
    times_skew(ap, j.p0, ap_p);              // A' P
    skew_times(j.p0, ap_p, p_ap_p);          // P A' P
    skew_times(j.p0, bp, p_bp);              // P B'
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) bpt[3 * a + b] = bp[3 * b + a];
    times_skew(bpt, j.p0, btp_p);            // B'^T P
    double* iap = s.ia.data() + 36 * j.parent;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        const int k = 3 * a + b;
        const double tr = bp[k] - ap_p[k];
        iap[6 * a + b] += ap[k];
        iap[6 * a + 3 + b] += tr;
        iap[6 * (3 + b) + a] += tr;          // the bottom-left block is the top-right's transpose
        iap[6 * (3 + a) + 3 + b] += cp[k] + p_bp[k] - btp_p[k] - p_ap_p[k];
      }
    double rf[3], rn[3], prf[3];
    r_mul(ri, pf, rf);
    r_mul(ri, pf + 3, rn);
    cross3(j.p0, rf, prf);
    double* pap = s.pa.data() + 6 * j.parent;
    for (int k = 0; k < 3; ++k) {
      pap[k] += rf[k];
      pap[3 + k] += rn[k] + prf[k];
    }
  }
  const double base[6] = {-s.gravity[0], -s.gravity[1], -s.gravity[2], 0.0, 0.0, 0.0};
  for (int i = 0; i < n; ++i) {   // pass 3: accelerations, from the base
    const SerialJoint& j = s.joints[i];
    double* ai = s.a.data() + 6 * i;
    motion_act_inv(r + 9 * i, j.p0, j.parent >= 0 ? s.a.data() + 6 * j.parent : base, ai);
    const double* ci = s.c.data() + 6 * i;
    for (int k = 0; k < 6; ++k) ai[k] += ci[k];
    const double* ui = s.u6.data() + 6 * i;
    double ua = 0.0;
    for (int k = 0; k < 6; ++k) ua += ui[k] * ai[k];
    qdd[i] = (s.u[i] - ua) / s.d[i];
    for (int k = 0; k < 3; ++k) ai[3 + k] += j.axis[k] * qdd[i];
  }
}

inline double sign(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : x); }  // np.sign: 0 -> 0, nan -> nan

// d/dt [q, q_dot] for state x = [q, q_dot] (2n) and delivered torque load (n), into out (2n).
inline void derivative(NativePlant& p, const double* x, const double* load, const double* coulomb,
                       const double* viscous, double* out) {
  const int n = p.n;
  for (int i = 0; i < n; ++i) {
    p.q[i] = x[i];
    p.v[i] = x[n + i];
    const double xi = coulomb[i] * sign(x[i]) + viscous[i] * x[n + i];
    p.tau[i] = load[i] - xi;
  }
  if (p.serial) {
    serial_aba(p.chain, x, x + n, p.tau.data(), out + n);
    for (int i = 0; i < n; ++i) out[i] = x[n + i];
    return;
  }
  const Vec& a = pinocchio::aba<double, 0, pinocchio::JointCollectionDefaultTpl, CRef, CRef, CRef>(
      p.model, p.data, CRef(p.q), CRef(p.v), CRef(p.tau), pinocchio::Convention::LOCAL);
  for (int i = 0; i < n; ++i) {
    out[i] = x[n + i];
    out[n + i] = a[i];
  }
}

// The serial chain of the geometry rows of ftc_plant_new; false when a joint is not revolute.
bool build_serial(Serial& s, int n, const int* parent, const int* kind, const double* geometry, const double* gravity) {
  s.joints.assign(n, SerialJoint());
  for (int i = 0; i < n; ++i) {
    const double* g = geometry + 26 * i;
    SerialJoint& j = s.joints[i];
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
  for (int k = 0; k < 3; ++k) s.gravity[k] = gravity[k];
  s.r.assign(9 * n, 0.0);
  s.v.assign(6 * n, 0.0);
  s.c.assign(6 * n, 0.0);
  s.ia.assign(36 * n, 0.0);
  s.pa.assign(6 * n, 0.0);
  s.u6.assign(6 * n, 0.0);
  s.d.assign(n, 0.0);
  s.u.assign(n, 0.0);
  s.a.assign(6 * n, 0.0);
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
  if (!build_serial(p->chain, n, parent, kind, geometry, gravity)) p->chain.joints.clear();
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
  if (on && p.chain.joints.empty()) return 0;
  p.serial = on != 0;
  return 1;
}

// q_ddot of the serial evaluation at (q, v, tau), n each, into qdd (a test compares it with Pinocchio's).
void ftc_serial_aba(void* plant, const double* q, const double* v, const double* tau, double* qdd) {
  NativePlant& p = *static_cast<NativePlant*>(plant);
  serial_aba(p.chain, q, v, tau, qdd);
}

int ftc_plant_nv(void* plant) { return static_cast<NativePlant*>(plant)->n; }

// x (2n) is advanced in place over m RK4 steps of h; loads is (2m + 1, n) row-major: the delivered
// torque at the stage times t_k + i h / 2. work must hold 10 n doubles.
void ftc_plant_advance(void* plant, double* x, const double* loads, const double* coulomb, const double* viscous,
                       double h, int m, double* work) {
  NativePlant& p = *static_cast<NativePlant*>(plant);
  const int n = p.n, w = 2 * n;
  double *k1 = work, *k2 = work + w, *k3 = work + 2 * w, *k4 = work + 3 * w, *y = work + 4 * w;
  const double half = 0.5 * h, sixth = h / 6.0;
  for (int j = 0; j < m; ++j) {
    const double* mid = loads + (2 * j + 1) * n;
    derivative(p, x, loads + 2 * j * n, coulomb, viscous, k1);
    for (int i = 0; i < w; ++i) y[i] = x[i] + half * k1[i];
    derivative(p, y, mid, coulomb, viscous, k2);
    for (int i = 0; i < w; ++i) y[i] = x[i] + half * k2[i];
    derivative(p, y, mid, coulomb, viscous, k3);
    for (int i = 0; i < w; ++i) y[i] = x[i] + h * k3[i];
    derivative(p, y, loads + (2 * j + 2) * n, coulomb, viscous, k4);
    for (int i = 0; i < w; ++i) x[i] = x[i] + sixth * (((k1[i] + 2.0 * (k2[i] + k3[i]))) + k4[i]);
  }
}

// B states x (B, 2n) row-major, each advanced as by ftc_plant_advance with its own loads (B, 2m + 1, n),
// coulomb (B, n) and viscous (B, n): the runs of a batch, one call.
void ftc_plant_advance_batch(void* plant, int rows, double* x, const double* loads, const double* coulomb,
                             const double* viscous, double h, int m, double* work) {
  const int n = static_cast<NativePlant*>(plant)->n;
  for (int r = 0; r < rows; ++r) {
    ftc_plant_advance(plant, x + 2 * n * r, loads + (2 * m + 1) * n * r, coulomb + n * r, viscous + n * r, h, m, work);
  }
}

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
