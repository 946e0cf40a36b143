/* ----------------------------------------------------------------------
   lmpsed plugin: pair style sph/split

   Overlay to pair sph/taitwater that takes the hydrostatic pressure p_H(z)
   of a level water column out of the pairwise pressure force:

     f_i += m_i m_j (p_H(x_i)/rho_i^2 + p_H(x_j)/rho_j^2) grad_i W_ij

   (p_H replaced by the ramp p_R of sph_common.h with "background pb")
   so that, together with sph/taitwater, the pairs act with p' = p - p_H
   only; fix sph/hydrostatic adds the missing -m_i grad p_H / rho_i as a
   body force. p_H from sph_common.h (Tait-consistent column).
   Nothing is added to drho, energies or the virial.
------------------------------------------------------------------------- */

#include "pair_sph_split.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "neigh_list.h"
#include "neighbor.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;

PairSPHSplit::PairSPHSplit(LAMMPS *lmp) : Pair(lmp)
{
  if (atom->rho_flag != 1) error->all(FLERR, "Pair sph/split requires atom attribute density (atom_style sph)");
  restartinfo = 0;
  single_enable = 0;
  writedata = 0;
  cut = nullptr;
  hrho = nullptr;
  nmax = 0;
}

PairSPHSplit::~PairSPHSplit()
{
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(cut);
  }
  memory->destroy(hrho);
}

void PairSPHSplit::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  double **x = atom->x;
  double **f = atom->f;
  double *rho = atom->rho;
  double *mass = atom->mass;
  int *type = atom->type;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  const int dim = domain->dimension;

  const int inum = list->inum;
  int *ilist = list->ilist;
  int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;

  // p_H / rho^2 of every owned and ghost atom, once per step (one pow per atom instead of per pair)
  const int nall = nlocal + atom->nghost;
  if (nall > nmax) {
    nmax = atom->nmax;
    memory->destroy(hrho);
    memory->create(hrho, nmax, "pair:sph/split:hrho");
  }
  for (int k = 0; k < nall; k++) hrho[k] = column.removed(x[k]) / (rho[k] * rho[k]);

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int itype = type[i];
    const double hi = hrho[i];
    int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const int jtype = type[j];
      const double delx = x[i][0] - x[j][0];
      const double dely = x[i][1] - x[j][1];
      const double delz = x[i][2] - x[j][2];
      const double rsq = delx * delx + dely * dely + delz * delz;
      if (rsq >= cutsq[itype][jtype]) continue;
      const double wfd = sph_common::lucy_wfd(sqrt(rsq), cut[itype][jtype], dim);
      const double hj = hrho[j];
      // the opposite of sph/taitwater's pressure part -m_i m_j (p_i/rho_i^2 + p_j/rho_j^2) wfd
      const double fpair = mass[itype] * mass[jtype] * (hi + hj) * wfd;
      f[i][0] += delx * fpair;
      f[i][1] += dely * fpair;
      f[i][2] += delz * fpair;
      if (newton_pair || j < nlocal) {
        f[j][0] -= delx * fpair;
        f[j][1] -= dely * fpair;
        f[j][2] -= delz * fpair;
      }
    }
  }
}

void PairSPHSplit::allocate()
{
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) setflag[i][j] = 0;
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  memory->create(cut, n + 1, n + 1, "pair:cut");
  for (int i = 0; i <= n; i++)
    for (int j = 0; j <= n; j++) cut[i][j] = 0.0;
}

/* ----------------------------------------------------------------------
   pair_style sph/split zs rho0 c0 gx gy gz
------------------------------------------------------------------------- */

void PairSPHSplit::settings(int narg, char **arg)
{
  const std::string problem = column.read(lmp, narg, arg);
  if (!problem.empty())
    error->all(FLERR, "Illegal pair_style sph/split command: {} (sph/split zs rho0 c0 gx gy gz [background pb])",
               problem);
}

/* ----------------------------------------------------------------------
   pair_coeff I J h
------------------------------------------------------------------------- */

void PairSPHSplit::coeff(int narg, char **arg)
{
  if (narg != 3) error->all(FLERR, "Incorrect args for pair_style sph/split coefficients: I J h");
  if (!allocated) allocate();
  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  const double cut_one = utils::numeric(FLERR, arg[2], false, lmp);
  if (cut_one <= 0.0) error->all(FLERR, "Incorrect args for pair_style sph/split coefficients: need h > 0");
  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      cut[i][j] = cut_one;
      setflag[i][j] = 1;
      count++;
    }
  if (count == 0) error->all(FLERR, "Incorrect args for pair coefficients");
}

void PairSPHSplit::init_style()
{
  neighbor->add_request(this);
}

double PairSPHSplit::init_one(int i, int j)
{
  if (setflag[i][j] == 0) error->all(FLERR, "All pair sph/split coeffs are not set");
  cut[j][i] = cut[i][j];
  return cut[i][j];
}
