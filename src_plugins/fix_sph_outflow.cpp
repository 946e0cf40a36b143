/* ----------------------------------------------------------------------
   lmpsed plugin: fix sph/outflow

   Open outflow boundary (a sink): atoms of the group inside the region
   are deleted. end_of_step checks every step whether an owned group atom
   is inside (one MPI_Allreduce) and forces a reneighbor on the next step,
   whose pre_exchange deletes every group atom then inside the region
   (compacting the arrays with AtomVec::copy as fix evaporate does).
   atom->natoms is decremented by exactly the number deleted (not reset
   from the sum of nlocal), so that LAMMPS' lost-atom check
   (thermo_modify lost error) still catches atoms lost anywhere else.
   setup() repeats the check, so that a run resumed from a restart file
   deletes on the same step as the uninterrupted run.

   AtomVec: see fix_sph_inflow.cpp (atom_vec.h is not shipped with the
   wheel; AtomVec::copy is called through its exported symbol).
------------------------------------------------------------------------- */

#include "fix_sph_outflow.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "region.h"
#include "update.h"

#include "atom_vec_calls.h"
#include "restart_common.h"

#include <cstring>
#include <vector>


using namespace LAMMPS_NS;
using namespace FixConst;

FixSPHOutflow::FixSPHOutflow(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), idregion(nullptr), region(nullptr), pending(0), ndeleted(0.0), mdeleted(0.0)
{
  if (narg != 5 || strcmp(arg[3], "region") != 0)
    error->all(FLERR, "Illegal fix sph/outflow command: fix ID group sph/outflow region R");
  idregion = utils::strdup(arg[4]);
  region = domain->get_region_by_id(idregion);
  if (!region) error->all(FLERR, "Fix sph/outflow: region {} does not exist", idregion);
  if (atom->molecular != Atom::ATOMIC) error->all(FLERR, "Fix sph/outflow needs an atomic system");

  vector_flag = 1;
  size_vector = 2;
  global_freq = 1;
  extvector = 1;
  restart_global = 1;
  force_reneighbor = 1;
  next_reneighbor = -1;
}

FixSPHOutflow::~FixSPHOutflow()
{
  delete[] idregion;
}

int FixSPHOutflow::setmask()
{
  return PRE_EXCHANGE | END_OF_STEP;
}

void FixSPHOutflow::init()
{
  region = domain->get_region_by_id(idregion);
  if (!region) error->all(FLERR, "Fix sph/outflow: region {} does not exist", idregion);
}

int FixSPHOutflow::any_inside()
{
  region->prematch();
  const double *const *x = atom->x;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  int flag = 0;
  for (int i = 0; i < nlocal && !flag; i++)
    if ((mask[i] & groupbit) && region->match(x[i][0], x[i][1], x[i][2])) flag = 1;
  int any = 0;
  MPI_Allreduce(&flag, &any, 1, MPI_INT, MPI_MAX, world);
  return any;
}

void FixSPHOutflow::setup(int /*vflag*/)
{
  pending = any_inside();
  if (pending) next_reneighbor = update->ntimestep + 1;
}

void FixSPHOutflow::end_of_step()
{
  if (any_inside()) {
    pending = 1;
    next_reneighbor = update->ntimestep + 1;
  }
}

void FixSPHOutflow::pre_exchange()
{
  if (!pending) return;
  pending = 0;
  region->prematch();
  double **x = atom->x;
  const int *mask = atom->mask;
  const int *type = atom->type;
  int nlocal = atom->nlocal;
  const int ntypes = atom->ntypes;
  std::vector<int> ndel(ntypes + 1, 0), ndel_all(ntypes + 1, 0);
  double mloc = 0.0;
  int i = 0;
  while (i < nlocal) {
    if ((mask[i] & groupbit) && region->match(x[i][0], x[i][1], x[i][2])) {
      if (!atom->mass) mloc += atom->rmass[i];
      ndel[type[i]]++;
      atom->avec->copy(nlocal - 1, i, 1);
      nlocal--;
    } else
      i++;
  }
  atom->nlocal = nlocal;
  atom->nghost = 0;    // dropped by the exchange that follows; the map is rebuilt from the owned atoms only

  // per-type mass: counts by type x masses, the same on any number of ranks; per-atom mass: summed
  MPI_Allreduce(ndel.data(), ndel_all.data(), ntypes + 1, MPI_INT, MPI_SUM, world);
  bigint n = 0;
  double mall = 0.0;
  for (int t = 1; t <= ntypes; t++) {
    n += ndel_all[t];
    if (atom->mass) mall += ndel_all[t] * atom->mass[t];
  }
  if (!atom->mass) MPI_Allreduce(&mloc, &mall, 1, MPI_DOUBLE, MPI_SUM, world);
  if (n == 0) return;
  atom->natoms -= n;
  if (atom->map_style != Atom::MAP_NONE) {
    atom->map_init();
    atom->map_set();
  }
  ndeleted += n;
  mdeleted += mall;
}

double FixSPHOutflow::compute_vector(int n)
{
  return n == 0 ? ndeleted : mdeleted;
}

void FixSPHOutflow::write_restart(FILE *fp)
{
  const double list[2] = {ndeleted, mdeleted};
  restart_common::write_global(comm, fp, list, 2);
}

void FixSPHOutflow::restart(char *buf)
{
  const auto *list = (const double *) buf;
  ndeleted = list[0];
  mdeleted = list[1];
}
