/* -*- c++ -*- ----------------------------------------------------------
   lmpsed plugin: Prandtl mixing-length eddy viscosity with the free-surface
   damping of Nezu & Nakagawa (1993), applied in the Morris viscous form
   (overlay to sph/taitwater or sph/taitwater/morris).
   Documentation: pair_sph_mixing_length.md
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(sph/mixing_length,PairSPHMixingLength);
// clang-format on
#else

#ifndef LMP_PAIR_SPH_MIXING_LENGTH_H
#define LMP_PAIR_SPH_MIXING_LENGTH_H

#include "pair.h"

namespace LAMMPS_NS {

class PairSPHMixingLength : public Pair {
 public:
  PairSPHMixingLength(class LAMMPS *);
  ~PairSPHMixingLength() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
  void *extract(const char *, int &) override;
  void *extract_peratom(const char *, int &) override;
  double memory_usage() override;

 protected:
  double kappa;       // von Karman constant K [-]
  int axis;           // 0, 1, 2: the bed-normal axis
  double ybed;        // bed level YB along axis [m]
  double depth;       // flow depth H [m]
  double numax;       // max of nu_t over all atoms at the last compute [m^2/s]
  int corrected;      // 1: G renormalised with the inverse of A_i = sum_j V_j (x_j - x_i) (x) grad_i W_ij
  int forces;         // 0: gradient and nu_t only (pair sph/taitwater/delta ... eddy applies the forces)
  double ncompute;    // computes so far (read by sph/taitwater/delta ... eddy: this style must come first)

  double **cut;       // kernel support h [m] per type pair (0: pair not set)
  int **active;       // 1 where pair_coeff set the type pair

  int nmax;           // size of the per-atom arrays
  double **grad;      // per atom: velocity gradient G_ab = d v_a / d x_b (9 entries, row-major), then
                      // (corrected) the 6 entries xx yy zz xy xz yz of A
  double *smag;       // per atom: |S| = sqrt(2 S:S) [1/s] (owned atoms)
  double *nut;        // per atom: eddy viscosity nu_t [m^2/s] (owned and ghost atoms)
  double *vol;        // per atom: volume m / rho [m^3] (owned and ghost atoms)
  int ncomp;          // number of grad[] components a run accumulates and communicates
  int cidx[15];       // their indices

  void allocate();
  void grow_work();
  void set_components();
  template <int DIM, int CORR> void gradient_loop();
  void gradient_pass();
  void renormalise(double *, int);
  void force_pass();
};

}    // namespace LAMMPS_NS

#endif
#endif
