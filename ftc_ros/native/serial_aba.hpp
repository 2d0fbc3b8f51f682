// The "serial" stage evaluation of the plant step: Featherstone's articulated-body algorithm for a
// tree of revolute joints, written once as a template over the number type T: double for one run
// (plant_step.cpp), a GCC vector of doubles for several runs at once, one per lane
// (serial_lanes.cpp). Each lane sees the same IEEE operations in the same order as the one-run
// evaluation (no fused multiply-add, no reassociation: -ffp-contract=off, no fast-math), so a
// batched row equals its single run bit for bit. No Eigen here: serial_lanes.cpp may be compiled
// for a wider instruction set than Pinocchio's library without touching its ABI.
#pragma once

#include <cmath>
#include <vector>

namespace ftc_native {

// Featherstone's articulated-body algorithm for a tree of revolute joints, written out with 3x3 and
// 6x6 arithmetic (no joint-model dispatch): the "serial" stage evaluation. Pinocchio's conventions:
// spatial vectors [linear; angular] in each joint's frame, liMi = placement * Rot(axis, q), the base
// accelerated by -gravity. The same dynamics as pinocchio::aba, in another order of operations (so
// equal to it within round-off, not bit for bit; test/test_native.py bounds the difference).
struct SerialJoint {   // plain data: shared by both translation units
  int parent = -1;                 // 0-based, -1: the base
  int aligned = -1;                // 0..2: revolute about x, y, z; -1: about an unaligned axis
  double axis[3] = {0, 0, 0};
  double r0[9], p0[3];             // the joint's placement in its parent's frame (row-major rotation)
  double inertia[36];              // the body's spatial inertia about the joint's origin, [lin; ang]
  double armature = 0.0;
};

// The chain as both translation units see it (a view of NativePlant's joints).
struct Chain {
  const SerialJoint* joints;
  int n;
  double gravity[3];
};

}  // namespace ftc_native

namespace {   // internal to each translation unit: each compiles its own copy, for its own instruction set

using ftc_native::Chain;
using ftc_native::SerialJoint;

template <class T> struct Scalar;
template <> struct Scalar<double> {
  static double splat(double x) { return x; }
  static void sincos_each(double q, double* s, double* c) { sincos(q, s, c); }   // glibc: both at once
  static double sign(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : x); }   // np.sign: 0 -> 0, nan -> nan
};
// Work of serial_aba_t, per joint: placements, velocities, bias terms, articulated inertias, ...
template <class T> struct SerialWork {
  std::vector<T> r, v, c, ia, pa, u6, d, u, a;
  void resize(int n) {
    const T zero = Scalar<T>::splat(0.0);
    r.assign(9 * n, zero);
    v.assign(6 * n, zero);
    c.assign(6 * n, zero);
    ia.assign(36 * n, zero);
    pa.assign(6 * n, zero);
    u6.assign(6 * n, zero);
    d.assign(n, zero);
    u.assign(n, zero);
    a.assign(6 * n, zero);
  }
};

template <class T, class A, class B>
inline void cross3(const A* a, const B* b, T* out) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

// out = R^T x
template <class T>
inline void rt_mul(const T* r, const T* x, T* out) {
  for (int i = 0; i < 3; ++i) out[i] = r[i] * x[0] + r[3 + i] * x[1] + r[6 + i] * x[2];
}

// out = R x
template <class T>
inline void r_mul(const T* r, const T* x, T* out) {
  for (int i = 0; i < 3; ++i) out[i] = r[3 * i] * x[0] + r[3 * i + 1] * x[1] + r[3 * i + 2] * x[2];
}

// A motion of the parent's frame in the child's (M = (r, p) places the child in the parent).
template <class T>
inline void motion_act_inv(const T* r, const double* p, const T* m, T* out) {
  T t[3], lin[3];
  cross3(p, m + 3, t);
  for (int k = 0; k < 3; ++k) lin[k] = m[k] - t[k];
  rt_mul(r, lin, out);
  rt_mul(r, m + 3, out + 3);
}

// out = R X R^T (3x3, row-major).
template <class T>
inline void rotate_sandwich(const T* r, const T* x, T* out) {
  T t[9];
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) t[3 * a + b] = r[3 * a] * x[b] + r[3 * a + 1] * x[3 + b] + r[3 * a + 2] * x[6 + b];
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) out[3 * a + b] = t[3 * a] * r[3 * b] + t[3 * a + 1] * r[3 * b + 1] + t[3 * a + 2] * r[3 * b + 2];
}

// out = X p^ (3x3): (X p^)_{ab} = sum_k X_ak p^_kb.
template <class T>
inline void times_skew(const T* x, const double* p, T* out) {
  for (int a = 0; a < 3; ++a) {
    const T* row = x + 3 * a;
    out[3 * a + 0] = row[1] * p[2] - row[2] * p[1];
    out[3 * a + 1] = row[2] * p[0] - row[0] * p[2];
    out[3 * a + 2] = row[0] * p[1] - row[1] * p[0];
  }
}

// out = p^ X (3x3): each column of X crossed by p.
template <class T>
inline void skew_times(const double* p, const T* x, T* out) {
  for (int b = 0; b < 3; ++b) {
    const T col[3] = {x[b], x[3 + b], x[6 + b]};
    T pc[3];
    cross3(p, col, pc);
    for (int a = 0; a < 3; ++a) out[3 * a + b] = pc[a];
  }
}

// Rotation about joint's axis by q, row-major.
template <class T>
inline void joint_rotation(const SerialJoint& j, const T& q, T* out) {
  T s, c;
  Scalar<T>::sincos_each(q, &s, &c);
  if (j.aligned >= 0) {
    const int a = j.aligned, b = (a + 1) % 3, e = (a + 2) % 3;
    const T zero = Scalar<T>::splat(0.0);
    for (int k = 0; k < 9; ++k) out[k] = zero;
    out[3 * a + a] = Scalar<T>::splat(1.0);
    out[3 * b + b] = c;
    out[3 * b + e] = -s;
    out[3 * e + b] = s;
    out[3 * e + e] = c;
    return;
  }
  const double* x = j.axis;
  const T t = 1.0 - c;
  out[0] = c + t * x[0] * x[0];        out[1] = t * x[0] * x[1] - s * x[2]; out[2] = t * x[0] * x[2] + s * x[1];
  out[3] = t * x[0] * x[1] + s * x[2]; out[4] = c + t * x[1] * x[1];        out[5] = t * x[1] * x[2] - s * x[0];
  out[6] = t * x[0] * x[2] - s * x[1]; out[7] = t * x[1] * x[2] + s * x[0]; out[8] = c + t * x[2] * x[2];
}

// q_ddot of the chain at (q, v) under tau (n each), into qdd: T = double for one run, Lanes for
// LANES runs at once (the same operations on each).
template <class T>
void serial_aba_t(const Chain& s, SerialWork<T>& w, const T* q, const T* qd, const T* tau, T* qdd) {
  const int n = s.n;
  const T zero = Scalar<T>::splat(0.0);
  T* r = w.r.data();
  for (int i = 0; i < n; ++i) {   // pass 1: placements, velocities, bias accelerations and forces
    const SerialJoint& j = s.joints[i];
    T rj[9];
    joint_rotation(j, q[i], rj);
    T* ri = r + 9 * i;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) ri[3 * a + b] = j.r0[3 * a] * rj[b] + j.r0[3 * a + 1] * rj[3 + b] + j.r0[3 * a + 2] * rj[6 + b];
    T* vi = w.v.data() + 6 * i;
    if (j.parent >= 0) {
      motion_act_inv(ri, j.p0, w.v.data() + 6 * j.parent, vi);
    } else {
      for (int k = 0; k < 6; ++k) vi[k] = zero;
    }
    const T sq[3] = {j.axis[0] * qd[i], j.axis[1] * qd[i], j.axis[2] * qd[i]};
    for (int k = 0; k < 3; ++k) vi[3 + k] += sq[k];
    T* ci = w.c.data() + 6 * i;
    cross3(vi, sq, ci);
    cross3(vi + 3, sq, ci + 3);
    T* ia = w.ia.data() + 36 * i;
    for (int k = 0; k < 36; ++k) ia[k] = Scalar<T>::splat(j.inertia[k]);
    T h[6];   // momentum I v, then the bias force v x* (I v)
    for (int a = 0; a < 6; ++a) {
      h[a] = zero;
      for (int b = 0; b < 6; ++b) h[a] += j.inertia[6 * a + b] * vi[b];
    }
    T* pa = w.pa.data() + 6 * i;
    T t1[3], t2[3];
    cross3(vi + 3, h, pa);
    cross3(vi + 3, h + 3, t1);
    cross3(vi, h, t2);
    for (int k = 0; k < 3; ++k) pa[3 + k] = t1[k] + t2[k];
  }
  for (int i = n - 1; i >= 0; --i) {   // pass 2: articulated inertias and bias forces, to the base
    const SerialJoint& j = s.joints[i];
    T* ia = w.ia.data() + 36 * i;
    T* pa = w.pa.data() + 6 * i;
    T* ui = w.u6.data() + 6 * i;
    for (int a = 0; a < 6; ++a) ui[a] = ia[6 * a + 3] * j.axis[0] + ia[6 * a + 4] * j.axis[1] + ia[6 * a + 5] * j.axis[2];
    w.d[i] = j.axis[0] * ui[3] + j.axis[1] * ui[4] + j.axis[2] * ui[5] + j.armature;
    w.u[i] = tau[i] - (j.axis[0] * pa[3] + j.axis[1] * pa[4] + j.axis[2] * pa[5]);
    if (j.parent < 0) continue;
    const T dinv = 1.0 / w.d[i];
    T art[36], pf[6];
    for (int a = 0; a < 6; ++a)
      for (int b = 0; b < 6; ++b) art[6 * a + b] = ia[6 * a + b] - ui[a] * ui[b] * dinv;
    const T* ci = w.c.data() + 6 * i;
    for (int a = 0; a < 6; ++a) {
      pf[a] = pa[a] + ui[a] * (w.u[i] * dinv);
      for (int b = 0; b < 6; ++b) pf[a] += art[6 * a + b] * ci[b];
    }
    // to the parent's frame: X = [[R, 0], [P R, R]] (forces, P = p^), IA_p += X art X^T, pA_p += X pf;
    // with art = [[A, B], [B^T, C]] and A' = R A R^T (B', C' alike) the blocks of X art X^T are
    // [[A', B' - A' P], [P A' + B'^T, C' + P B' - B'^T P - P A' P]].
    const T* ri = r + 9 * i;
    T blk[3][9], rot[3][9];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        blk[0][3 * a + b] = art[6 * a + b];
        blk[1][3 * a + b] = art[6 * a + 3 + b];
        blk[2][3 * a + b] = art[6 * (3 + a) + 3 + b];
      }
    for (int k = 0; k < 3; ++k) rotate_sandwich(ri, blk[k], rot[k]);
    const T *ap = rot[0], *bp = rot[1], *cp = rot[2];
    T ap_p[9], p_ap_p[9], p_bp[9], btp_p[9], bpt[9];
    times_skew(ap, j.p0, ap_p);              // A' P
    skew_times(j.p0, ap_p, p_ap_p);          // P A' P
    skew_times(j.p0, bp, p_bp);              // P B'
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) bpt[3 * a + b] = bp[3 * b + a];
    times_skew(bpt, j.p0, btp_p);            // B'^T P
    T* iap = w.ia.data() + 36 * j.parent;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        const int k = 3 * a + b;
        const T tr = bp[k] - ap_p[k];
        iap[6 * a + b] += ap[k];
        iap[6 * a + 3 + b] += tr;
        iap[6 * (3 + b) + a] += tr;          // the bottom-left block is the top-right's transpose
        iap[6 * (3 + a) + 3 + b] += cp[k] + p_bp[k] - btp_p[k] - p_ap_p[k];
      }
    T rf[3], rn[3], prf[3];
    r_mul(ri, pf, rf);
    r_mul(ri, pf + 3, rn);
    cross3(j.p0, rf, prf);
    T* pap = w.pa.data() + 6 * j.parent;
    for (int k = 0; k < 3; ++k) {
      pap[k] += rf[k];
      pap[3 + k] += rn[k] + prf[k];
    }
  }
  const T base[6] = {Scalar<T>::splat(-s.gravity[0]), Scalar<T>::splat(-s.gravity[1]),
                     Scalar<T>::splat(-s.gravity[2]), zero, zero, zero};
  for (int i = 0; i < n; ++i) {   // pass 3: accelerations, from the base
    const SerialJoint& j = s.joints[i];
    T* ai = w.a.data() + 6 * i;
    motion_act_inv(r + 9 * i, j.p0, j.parent >= 0 ? w.a.data() + 6 * j.parent : base, ai);
    const T* ci = w.c.data() + 6 * i;
    for (int k = 0; k < 6; ++k) ai[k] += ci[k];
    const T* ui = w.u6.data() + 6 * i;
    T ua = zero;
    for (int k = 0; k < 6; ++k) ua += ui[k] * ai[k];
    qdd[i] = (w.u[i] - ua) / w.d[i];
    for (int k = 0; k < 3; ++k) ai[3 + k] += j.axis[k] * qdd[i];
  }
}

// The torque the joints feel at x = [q, q_dot]: the delivered torque load less Eq. 46's friction,
// tau_i = load_i - (c_i sgn(q_i) + b_i q_dot_i), for both engines (n values into tau).
template <class T>
inline void net_torque(int n, const T* x, const T* load, const T* coulomb, const T* viscous, T* tau) {
  for (int i = 0; i < n; ++i) {
    const T xi = coulomb[i] * Scalar<T>::sign(x[i]) + viscous[i] * x[n + i];
    tau[i] = load[i] - xi;
  }
}

// d/dt [q, q_dot] of the serial engine for x = [q, q_dot] (2n) under the delivered torque load (n),
// into out (2n); T = Lanes: LANES runs, each with its own coulomb and viscous coefficients.
template <class T>
inline void serial_derivative(const Chain& s, SerialWork<T>& w, const T* x, const T* load, const T* coulomb,
                              const T* viscous, T* tau, T* out) {
  const int n = s.n;
  net_torque(n, x, load, coulomb, viscous, tau);
  serial_aba_t(s, w, x, x + n, tau, out + n);
  for (int i = 0; i < n; ++i) out[i] = x[n + i];
}

// x (2n) over m RK4 steps of h (paper Eq. 3 integrated as ftc_ros.arm.plant.Plant.advance does);
// stage(y, index, out) writes d/dt [q, q_dot] at y under the delivered torque of stage time index
// (t_k + index h / 2). work holds 5 (2n) values of T.
template <class T, class Stage>
inline void rk4(T* x, int n, double h, int m, T* work, Stage&& stage) {
  const int w = 2 * n;
  T *k1 = work, *k2 = work + w, *k3 = work + 2 * w, *k4 = work + 3 * w, *y = work + 4 * w;
  const double half = 0.5 * h, sixth = h / 6.0;
  for (int j = 0; j < m; ++j) {
    stage(x, 2 * j, k1);
    for (int i = 0; i < w; ++i) y[i] = x[i] + half * k1[i];
    stage(y, 2 * j + 1, k2);
    for (int i = 0; i < w; ++i) y[i] = x[i] + half * k2[i];
    stage(y, 2 * j + 1, k3);
    for (int i = 0; i < w; ++i) y[i] = x[i] + h * k3[i];
    stage(y, 2 * j + 2, k4);
    for (int i = 0; i < w; ++i) x[i] = x[i] + sixth * (((k1[i] + 2.0 * (k2[i] + k3[i]))) + k4[i]);
  }
}

}  // namespace
