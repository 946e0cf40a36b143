/* ----------------------------------------------------------------------
   lmpsed plugin: fix sph/vestsync

   LAMMPS' fix sph sets vest = v for its owned atoms in setup_pre_force,
   after the ghost atoms were last communicated, so that at every run
   set-up (including a "run 0" between stages of a simulation) the ghosts
   keep a stale velocity estimate and the set-up forces depend on the
   number of MPI ranks. This fix, defined after fix sph, sends vest to the
   ghosts once more in setup_pre_force, before the set-up forces.
------------------------------------------------------------------------- */

#include "fix_sph_vestsync.h"

#include "atom.h"
#include "comm.h"
#include "error.h"

using namespace LAMMPS_NS;
using namespace FixConst;

FixSPHVestSync::FixSPHVestSync(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg)
{
  if (narg != 3) error->all(FLERR, "Illegal fix sph/vestsync command: no arguments expected");
  if (atom->vest_flag != 1) error->all(FLERR, "Fix sph/vestsync requires atom attribute vest (atom_style sph)");
  comm_forward = 3;
}

int FixSPHVestSync::setmask()
{
  return PRE_FORCE;
}

void FixSPHVestSync::setup_pre_force(int)
{
  comm->forward_comm(this);
}

int FixSPHVestSync::pack_forward_comm(int n, int *list, double *buf, int, int *)
{
  double **vest = atom->vest;
  int m = 0;
  for (int i = 0; i < n; i++) {
    const int j = list[i];
    buf[m++] = vest[j][0];
    buf[m++] = vest[j][1];
    buf[m++] = vest[j][2];
  }
  return m;
}

void FixSPHVestSync::unpack_forward_comm(int n, int first, double *buf)
{
  double **vest = atom->vest;
  int m = 0;
  const int last = first + n;
  for (int i = first; i < last; i++) {
    vest[i][0] = buf[m++];
    vest[i][1] = buf[m++];
    vest[i][2] = buf[m++];
  }
}
