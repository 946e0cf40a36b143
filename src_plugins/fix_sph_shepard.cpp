/* ----------------------------------------------------------------------
   lmpsed plugin: fix sph/shepard

   Every N steps (on steps that are multiples of N, never at set-up) the
   density of each owned atom in the group is replaced by its Shepard
   (zeroth-order corrected) interpolation

     rho_i = sum_j m_j W_ij / sum_j (m_j / rho_j) W_ij ,

   the sums over i itself and its neighbours j in the group, with the
   Lucy kernel of support h (that of sph/taitwater). Done in pre_force,
   after the atoms have moved and before the pair styles use rho; the
   new densities are then sent to the ghost atoms.
------------------------------------------------------------------------- */

#include "fix_sph_shepard.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair.h"
#include "update.h"

#include "sph_common.h"

#include <cmath>

using namespace LAMMPS_NS;
using namespace FixConst;

using sph_common::lucy_w;

FixSPHShepard::FixSPHShepard(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), rhonew(nullptr), list(nullptr)
{
  if (atom->rho_flag != 1)
    error->all(FLERR, "Fix sph/shepard requires atom attribute density, e.g. in atom_style sph");
  if (narg != 5) error->all(FLERR, "Illegal fix sph/shepard command: fix ID group sph/shepard N h");
  nfreq = utils::inumeric(FLERR, arg[3], false, lmp);
  cut = utils::numeric(FLERR, arg[4], false, lmp);
  if (nfreq < 0 || cut <= 0.0) error->all(FLERR, "Illegal fix sph/shepard command: need N >= 0 and h > 0");
  nmax = 0;
  comm_forward = 1;
}

FixSPHShepard::~FixSPHShepard()
{
  memory->destroy(rhonew);
}

int FixSPHShepard::setmask()
{
  int mask = 0;
  mask |= PRE_FORCE;
  return mask;
}

void FixSPHShepard::init()
{
  if (!force->pair) error->all(FLERR, "Fix sph/shepard requires a pair style");
  if (cut > force->pair->cutforce + neighbor->skin)
    error->all(FLERR, "Fix sph/shepard: h = {} exceeds the neighbour list cut-off {}", cut,
               force->pair->cutforce + neighbor->skin);
  neighbor->add_request(this, NeighConst::REQ_FULL);
}

void FixSPHShepard::init_list(int /*id*/, NeighList *ptr)
{
  list = ptr;
}

/* ---------------------------------------------------------------------- */

void FixSPHShepard::pre_force(int /*vflag*/)
{
  if (nfreq == 0 || update->ntimestep % nfreq != 0) return;

  if (atom->nmax > nmax) {
    nmax = atom->nmax;
    memory->destroy(rhonew);
    memory->create(rhonew, nmax, "sph/shepard:rhonew");
  }

  double **x = atom->x;
  double *rho = atom->rho;
  double *mass = atom->mass;
  int *type = atom->type;
  int *mask = atom->mask;
  const int dim = domain->dimension;
  const double cutsq = cut * cut;
  const double w0 = lucy_w(0.0, cut, dim);

  const int inum = list->inum;
  int *ilist = list->ilist;
  int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    rhonew[i] = rho[i];
    if (!(mask[i] & groupbit)) continue;
    const double mi = mass[type[i]];
    double num = mi * w0;
    double den = mi / rho[i] * w0;
    int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      if (!(mask[j] & groupbit)) continue;
      const double delx = x[i][0] - x[j][0];
      const double dely = x[i][1] - x[j][1];
      const double delz = x[i][2] - x[j][2];
      const double rsq = delx * delx + dely * dely + delz * delz;
      if (rsq >= cutsq) continue;
      const double mw = mass[type[j]] * lucy_w(rsq, cut, dim);
      num += mw;
      den += mw / rho[j];
    }
    rhonew[i] = num / den;
  }
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    rho[i] = rhonew[i];
  }
  comm->forward_comm(this);
}

/* ---------------------------------------------------------------------- */

int FixSPHShepard::pack_forward_comm(int n, int *list, double *buf, int /*pbc_flag*/, int * /*pbc*/)
{
  double *rho = atom->rho;
  for (int i = 0; i < n; i++) buf[i] = rho[list[i]];
  return n;
}

void FixSPHShepard::unpack_forward_comm(int n, int first, double *buf)
{
  double *rho = atom->rho;
  for (int i = 0; i < n; i++) rho[first + i] = buf[i];
}

double FixSPHShepard::memory_usage()
{
  return (double) nmax * sizeof(double);
}
