/* -*- c++ -*- ----------------------------------------------------------
   lmpsed plugin: what the fixes that carry per-atom state through a
   restart file share (not a style): fix sph/xsph, fix sph/shift,
   fix restart/forces.

   Such a fix
     - registers Atom::RESTART in its constructor (pack_restart is called
       for every owned atom by write_restart),
     - writes a global "valid" flag (write_restart(FILE *)): the values it
       packs belong to the atoms they are packed with only if no init()
       came between the last evaluation and the write (write_restart
       without "noinit" runs init() and migrates atoms first, which the
       fix cannot follow),
     - when read back (restart(char *), on every rank, then
       unpack_restart per owned atom) keeps the values in a Saved array
       that moves with its atoms (Atom::GROW: exchange, sort) until the
       first set-up after read_restart uses them, and frees it there.

   Per-atom layout in atom->extra as LAMMPS expects: each fix's block of
   an atom starts with its own length (values + 1).
------------------------------------------------------------------------- */

#ifndef LMP_RESTART_COMMON_H
#define LMP_RESTART_COMMON_H

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix.h"
#include "memory.h"

#include <cstdio>
#include <cstring>

namespace LAMMPS_NS {
namespace restart_common {

// per-atom values read from a restart file; rows follow the atoms through Atom::GROW callbacks
struct Saved {
  int width = 0;           // values per atom
  int nmax = 0;            // rows allocated
  double **a = nullptr;

  void grow(Memory *memory, int n)
  {
    if (n <= nmax) return;
    memory->grow(a, n, width, "lmpsed:restart_saved");
    for (int i = nmax; i < n; i++)
      for (int k = 0; k < width; k++) a[i][k] = 0.0;
    nmax = n;
  }
  void copy(int i, int j)
  {
    for (int k = 0; k < width; k++) a[j][k] = a[i][k];
  }
  int pack(int i, double *buf) const
  {
    for (int k = 0; k < width; k++) buf[k] = a[i][k];
    return width;
  }
  int unpack(int i, const double *buf)
  {
    for (int k = 0; k < width; k++) a[i][k] = buf[k];
    return width;
  }
  void destroy(Memory *memory)
  {
    memory->destroy(a);
    a = nullptr;
    nmax = 0;
  }
};

// the values of atom `i` (index nlocal of the caller) stored by the nth fix in atom->extra
inline const double *extra_values(Atom *atom, int i, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int k = 0; k < nth; k++) m += static_cast<int>(extra[i][m]);
  return &extra[i][m + 1];
}

// global restart record of n doubles, written by rank 0 (write_restart(FILE *) is called on every rank)
inline void write_global(Comm *comm, FILE *fp, const double *list, int n)
{
  if (comm->me == 0) {
    const int size = n * sizeof(double);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(list, sizeof(double), n, fp);
  }
}

}    // namespace restart_common

// Base of the fixes that carry per-atom state through a restart file (fix sph/xsph, sph/shift, restart/forces):
// the values read back wait in `saved`, moving with their atoms, while `restore` is set; the callbacks LAMMPS
// calls for that are here once. A derived fix sets saved.width in its constructor and writes pack_restart,
// write_restart and restart (which sets restore) itself. Not a style.
class FixCarriedState : public Fix {
 public:
  FixCarriedState(class LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg) {}
  void unpack_restart(int nlocal, int nth) override
  {
    if (!restore) return;
    saved.grow(memory, nlocal + 1);
    saved.unpack(nlocal, restart_common::extra_values(atom, nlocal, nth));
  }
  int size_restart(int /*nlocal*/) override { return saved.width + 1; }
  int maxsize_restart() override { return saved.width + 1; }
  void grow_arrays(int n) override
  {
    if (restore) saved.grow(memory, n);
  }
  void copy_arrays(int i, int j, int /*delflag*/) override
  {
    if (restore) saved.copy(i, j);
  }
  int pack_exchange(int i, double *buf) override { return restore ? saved.pack(i, buf) : 0; }
  int unpack_exchange(int nlocal, double *buf) override { return restore ? saved.unpack(nlocal, buf) : 0; }
  // fix_modify ID restore no: the values read back are dropped and the first set-up evaluates as any set-up does
  // (a resume from a checkpoint at a stage's end, where the uninterrupted run sets up afresh)
  int modify_param(int narg, char **arg) override
  {
    if (strcmp(arg[0], "restore") != 0) return 0;
    if (narg < 2 || strcmp(arg[1], "no") != 0)
      error->all(FLERR, "Illegal fix_modify {} restore: the only value is 'no'", id);
    restore = 0;
    saved.destroy(memory);
    return 2;
  }

 protected:
  int restore = 0;    // 1: values read from a restart file wait for the first set-up
  restart_common::Saved saved;
};

}    // namespace LAMMPS_NS

#endif
