/* -*- c++ -*- ----------------------------------------------------------
   lmpsed plugin: density diffusion (delta-SPH) as an overlay term to
   pair sph/taitwater. Documentation: pair_sph_delta.md
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(sph/delta,PairSPHDelta);
// clang-format on
#else

#ifndef LMP_PAIR_SPH_DELTA_H
#define LMP_PAIR_SPH_DELTA_H

#include "pair.h"

#include <cmath>
#include <vector>

namespace LAMMPS_NS {

class PairSPHDelta : public Pair {
 public:
  enum { MOLTENI = 0, ANTUONO = 1, FOURTAKAS = 2 };
  enum { PAIRWISE = 1, GLOBAL = 2 };

  PairSPHDelta(class LAMMPS *);
  ~PairSPHDelta() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
  double memory_usage() override;

 protected:
  int variant;        // MOLTENI, ANTUONO or FOURTAKAS
  int dissipative;    // 0, PAIRWISE (sign-limited antisymmetric flux) or GLOBAL (energy-raising pairs scaled)
  double *dpos, *dneg;           // GLOBAL: per atom, the contributions of energy-raising / other pairs
  double *ewt;                   // GLOBAL: per atom (owned and ghosts), m p / (rho^2 c0^2), the Tait energy's weight
  double power_pos, power_neg;   // GLOBAL: their elastic-energy rates on this processor [W]
  double lambda;                 // GLOBAL: the factor of the last step
  int commstage;                 // 0: reverse comm of renorm (ANTUONO), 1: of dpos, dneg
  int gradient_delta_pairs = 0;  // 1: the ANTUONO gradient over the pairs with delta != 0 only (the fused style,
                                 // whose list also holds the pairs without diffusion)
  void global_loop();
  // GLOBAL: one pair's diffusion di (to i) and dj (to j, where to_j) filed by the sign of its rate of change of
  // the Tait elastic energy, c0^2 (ewt_i di + ewt_j dj): the energy-raising ones into posi / dpos and ppos
  void limit_pair(double c0, double ewi, int j, double di, double dj, bool to_j, double &ppos, double &pneg,
                  double &posi, double &negi) const
  {
    const double power = c0 * c0 * (ewi * di + ewt[j] * dj);
    if (power > 0.0) {
      ppos += power;
      posi += di;
      if (to_j) dpos[j] += dj;
    } else {
      pneg += power;
      negi += di;
      if (to_j) dneg[j] += dj;
    }
  }
  void limit_weights();                       // GLOBAL: ewt of owned and ghost atoms, dpos = dneg = 0
  void limit_finish(double ppos, double pneg);  // GLOBAL: lambda from all ranks, drho += dneg + lambda dpos
  double grav[3];     // gravity vector (FOURTAKAS) [m/s^2]
  double rho0ref;     // reference density (FOURTAKAS) [kg/m^3]
  double gamma;       // Tait exponent (FOURTAKAS)
  double ser[6];      // Taylor coefficients of (1 + a)^(1/gamma) - 1 (FOURTAKAS)
  void series()
  {
    const double e = 1.0 / gamma;
    ser[0] = e;
    for (int k = 1; k < 6; k++) ser[k] = ser[k - 1] * (e - k) / (k + 1);
  }
  // psi_ij . grad_i W_ij and psi_ji . grad_j W_ji of the single-pass variants (MOLTENI, FOURTAKAS) for one
  // pair: wfd = dW/dr / r, drhoij = rho_j - rho_i, del = x_i - x_j, agam = gamma / c0^2 of the pair.
  // FOURTAKAS: rho^H_ji / rho0 = (1 + a)^(1/gamma) - 1, a = gamma g.r_ji / c0^2, and rho^H_ij with -a,
  // by the Taylor series to a^6 where |a| < 0.01 (remainder < 1e-16), pow() beyond
  template <int VARIANT>
  void single_pass_flux(double wfd, double drhoij, double delx, double dely, double delz, double agam_ij,
                        double &si, double &sj) const
  {
    if (VARIANT == MOLTENI) {
      si = -2.0 * wfd * drhoij;
      sj = -si;
      return;
    }
    const double a = -agam_ij * (grav[0] * delx + grav[1] * dely + grav[2] * delz);
    double fji, fij;
    if (fabs(a) < 0.01) {
      const double a2 = a * a;
      const double odd = a * (ser[0] + a2 * (ser[2] + a2 * ser[4]));
      const double even = a2 * (ser[1] + a2 * (ser[3] + a2 * ser[5]));
      fji = odd + even;
      fij = even - odd;
    } else {
      fji = pow(1.0 + a, 1.0 / gamma) - 1.0;
      fij = pow(1.0 - a, 1.0 / gamma) - 1.0;
    }
    si = -2.0 * wfd * (drhoij - rho0ref * fji);
    sj = -2.0 * wfd * (-drhoij - rho0ref * fij);
  }

  // psi_ij . grad_i W_ij of ANTUONO for one pair (and -that for j): gi, gj the renormalised density gradients
  void antuono_flux(double wfd, double drhoij, double delx, double dely, double delz, const double *gi,
                    const double *gj, double &si, double &sj) const
  {
    const double gsum = (gi[0] + gj[0]) * delx + (gi[1] + gj[1]) * dely + (gi[2] + gj[2]) * delz;
    si = wfd * (-2.0 * drhoij - gsum);
    sj = -si;
  }

  double **cut;       // kernel support radius h [m]
  double **delta;     // delta coefficient [-]
  double **csound;    // c0 [m/s]
  double **kfac, **dcoef, **agam;   // per type pair, set in init_one: Lucy dW/dr / (h - r)^2, delta h c0 / 2, gamma / c0^2

  int nmax;           // size of the per-atom work arrays
  double **renorm;    // per atom: 6 symmetric entries of A, 3 of b (ANTUONO)
  double **grad;      // per atom: renormalised density gradient (ANTUONO)

  void allocate();
  void grow_work();
  double *vol;        // per atom: volume m/rho (owned and ghosts)
  void gradient_pass();
  void volumes();
  void pair_tables(int, int);
  template <int RECORD> void gradient_loop();
  template <int VARIANT> void diffusion_loop();
  // RECORD (the fused style's ANTUONO): gradient_loop also files every pair of the list within its type pair's
  // support, in the list's order (near_j; list entry ii's from near_first[ii] to near_first[ii + 1]), so that
  // the force loop that follows in the same compute() skips the list's pairs beyond it (a quarter of a list with
  // a skin of 0.3 ds, each one a distance and a mispredicted branch)
  int record_pairs = 0;
  std::vector<int> near_j, near_first;
  std::vector<double> near_r;    // their distances
  std::vector<double> uniform_cutsq;    // per i type: the support squared where every j type has the same, else -1
};

}    // namespace LAMMPS_NS

#endif
#endif
