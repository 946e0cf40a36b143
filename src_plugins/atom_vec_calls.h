/* -*- c++ -*- ----------------------------------------------------------
   lmpsed plugin: the two AtomVec members that fix sph/inflow and fix
   sph/outflow call (not a style). atom_vec.h is not shipped with the
   lammps wheel; these members are exported by liblammps and no atom
   style of this build overrides them (checked with nm), so calling them
   non-virtually through this declaration is the virtual call. A LAMMPS
   build whose atom styles override them (e.g. KOKKOS) needs atom_vec.h.
------------------------------------------------------------------------- */

#ifndef LMP_ATOM_VEC_CALLS_H
#define LMP_ATOM_VEC_CALLS_H

namespace LAMMPS_NS {
class AtomVec {
 public:
  void create_atom(int, double *);
  void copy(int, int, int);
};
}    // namespace LAMMPS_NS

#endif
