// The serial engine over a batch, LANES runs at a time (ftc_plant_advance_batch calls it): each
// quantity of serial_aba_t is a GCC vector of LANES doubles, one run per lane (serial_aba.hpp says
// why a lane equals its single run bit for bit). Compiled apart from plant_step.cpp so that it may use
// a wider instruction set (build.py: -mavx2 where the machine has it) than Pinocchio's library.

#include "serial_aba.hpp"

#ifndef FTC_LANES
#define FTC_LANES 4
#endif

namespace {

constexpr int LANES = FTC_LANES;
typedef double Lanes __attribute__((vector_size(8 * LANES)));

template <> struct Scalar<Lanes> {
  static Lanes splat(double x) {
    Lanes out;
    for (int l = 0; l < LANES; ++l) out[l] = x;
    return out;
  }
  static void sincos_each(const Lanes& q, Lanes* s, Lanes* c) {
    for (int l = 0; l < LANES; ++l) {
      double sl, cl;
      sincos(q[l], &sl, &cl);
      (*s)[l] = sl;
      (*c)[l] = cl;
    }
  }
  static Lanes sign(const Lanes& x) {
    Lanes out;
    for (int l = 0; l < LANES; ++l) out[l] = Scalar<double>::sign(x[l]);
    return out;
  }
};

}  // namespace

extern "C" {

int ftc_serial_lanes() { return LANES; }

// rows states x (rows, 2n) row-major, each advanced as ftc_plant_advance advances one, with its own loads
// (rows, 2m + 1, n), coulomb (rows, n) and viscous (rows, n); a last group of fewer than LANES rows
// fills its spare lanes with copies of its last row (computed, not written back).
void ftc_serial_advance_lanes(const ftc_native::Chain* chain, int rows, double* x, const double* loads,
                              const double* coulomb, const double* viscous, double h, int m) {
  const int n = chain->n, w = 2 * n, stride = (2 * m + 1) * n;
  SerialWork<Lanes> work;
  work.resize(n);
  std::vector<Lanes> buf(5 * w + w + 3 * n + n);
  Lanes *rk = buf.data(), *xs = rk + 5 * w, *cs = xs + w, *vs = cs + n, *tau = vs + n, *load = tau + n;
  for (int first = 0; first < rows; first += LANES) {
    const int take = rows - first < LANES ? rows - first : LANES;
    auto row = [&](int l) { return first + (l < take ? l : take - 1); };
    for (int l = 0; l < LANES; ++l) {
      for (int i = 0; i < w; ++i) xs[i][l] = x[w * row(l) + i];
      for (int i = 0; i < n; ++i) {
        cs[i][l] = coulomb[n * row(l) + i];
        vs[i][l] = viscous[n * row(l) + i];
      }
    }
    int loaded = -1;
    rk4(xs, n, h, m, rk, [&](const Lanes* y, int index, Lanes* out) {
      if (index != loaded) {   // the delivered torques at stage time index, one lane per run
        for (int l = 0; l < LANES; ++l)
          for (int i = 0; i < n; ++i) load[i][l] = loads[stride * row(l) + index * n + i];
        loaded = index;
      }
      serial_derivative(*chain, work, y, load, cs, vs, tau, out);
    });
    for (int l = 0; l < take; ++l)
      for (int i = 0; i < w; ++i) x[w * (first + l) + i] = xs[i][l];
  }
}

}  // extern "C"
