/* -*- c++ -*- ----------------------------------------------------------
   lmpsed plugin: particle shifting (Lind et al. 2012, with the
   anti-clumping term of Monaghan 2000) for particles integrated by
   fix sph, with a free-surface treatment.
   Documentation: fix_sph_shift.md
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(sph/shift,FixSPHShift);
// clang-format on
#else

#ifndef LMP_FIX_SPH_SHIFT_H
#define LMP_FIX_SPH_SHIFT_H

#include "fix.h"
#include "restart_common.h"
#include "sph_common.h"

#include <vector>

namespace LAMMPS_NS {

class FixSPHShift : public FixCarriedState {
 public:
  FixSPHShift(class LAMMPS *, int, char **);
  ~FixSPHShift() override;
  int setmask() override;
  void init() override;
  void init_list(int, class NeighList *) override;
  void setup(int) override;
  void initial_integrate(int) override;
  void setup_pre_force(int) override;
  void pre_force(int) override;
  void post_force(int) override;
  void reset_dt() override;
  double compute_vector(int) override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
  double memory_usage() override;

  // restart: the shift of the last step (per atom) and its statistics, used instead of a new evaluation
  // at the first set-up
  void write_restart(FILE *) override;
  void restart(char *) override;
  int pack_restart(int, double *) override;

 protected:
  double coeff;       // A of D = A (H/2) U dt [-]
  double cut;         // kernel support radius H [m]
  double spacing;     // particle spacing ds [m] (the anti-clumping reference W(ds))
  double lambda_s;    // kernel sum below which a particle is a free-surface particle [-]
  double cap;         // largest shift per step, in ds [-]
  double uref;        // fixed reference velocity [m/s]; < 0: the group's largest speed each step
  double dtv;
  int support_bit;    // group whose atoms fill the kernel (fluid, walls, grain surface particles)
  int nmax;
  double **dr;        // shift of owned atoms for the next step [m]
  double *lambda;     // kernel sum of owned and ghost group atoms [-]
  double **gradc;     // concentration gradient of owned atoms (ghosts: their shares, newton on) [1/m]
  double **nsum;      // sum of W_ij (x_j - x_i) over surface neighbours j, and a flag (any) [m]
  int revmode;        // reverse comm: 0 lambda and gradc, 1 nsum
  std::vector<unsigned char> surface;    // per owned and ghost atom: 1 if a free-surface atom (pass 2)
  std::vector<unsigned char> cells;      // pass 2's filter: 1 for a cell in or next to one holding a surface atom
  std::vector<unsigned char> near;       // per owned atom: a surface atom, or in a cell marked in cells
  int ready;
  double last[4];     // largest |dr| [m], surface / near-surface / interior counts of the last evaluation
  class NeighList *list;
  int valid;          // restart: dr belongs to the owned atoms in their order (no init() since the last evaluation)
  int grow_registered;
  int pair_sums;      // 1: the first pass's sums come from pair sph/taitwater/delta's loop (sums pair)
  sph_common::ShiftSums *sums;  // sums pair: the pair style's, set at init() (the pair adds to lambda and gradc)
  double pair_count;  // the pair's evaluation count at this step's pre_force
  enum { OWN, PAIR };
  void evaluate(int);         // dr from the first pass's sums (OWN: own_sums; PAIR: the pair's)
  void own_sums();            // the first pass over the half list
  void kernel_constants(sph_common::ShiftSums &) const;
  void zero_sums();
  void finish_sums();         // reverse comm, self term, lambda to the ghosts
  void mark_near_surface(const unsigned char *surf, int nall);    // near[] for pass 2
  void check_pair_sums();     // sums pair: the pair's = own, at each set-up
  void use_saved();
  void grow_work();    // dr, lambda, gradc, nsum for atom->nmax atoms
};

}    // namespace LAMMPS_NS

#endif
#endif
