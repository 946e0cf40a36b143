/* ----------------------------------------------------------------------
   lmpsed plugin: fix sph/hydrostatic

     fix ID group sph/hydrostatic zs rho0 c0 gx gy gz [grain]

   fluid (default): f_i += m_i rho_H(x_i) |g| up / rho_i  (= -m_i grad p_H / rho_i)
   grain:           f_i += rho_H(x_i) |g| V_sub up, V_sub = the part of the
                    atom's sphere (2D: circle, per unit length) below the
                    surface level zs (Archimedes with the column of
                    sph_common.h; rho_H at the centre, rho0 above zs)
   The pairs of pair sph/split miss exactly this force; with it the fluid
   and a grain resolved by boundary particles feel the whole pressure.
   Global vector (3): total force added on all processors [N].
------------------------------------------------------------------------- */

#include "fix_sph_hydrostatic.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

static constexpr double PI = 3.14159265358979323846;

FixSPHHydrostatic::FixSPHHydrostatic(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), grain(0), force_flag(0)
{
  if (narg < 9)
    error->all(FLERR, "Illegal fix sph/hydrostatic command: fix ID group sph/hydrostatic zs rho0 c0 gx gy gz "
                      "[grain] [background pb]");
  const double zs = utils::numeric(FLERR, arg[3], false, lmp);
  const double rho0 = utils::numeric(FLERR, arg[4], false, lmp);
  const double c0 = utils::numeric(FLERR, arg[5], false, lmp);
  double g[3];
  for (int k = 0; k < 3; k++) g[k] = utils::numeric(FLERR, arg[6 + k], false, lmp);
  if (rho0 <= 0.0 || c0 <= 0.0) error->all(FLERR, "Fix sph/hydrostatic: rho0 and c0 must be > 0");
  if (g[0] == 0.0 && g[1] == 0.0 && g[2] == 0.0)
    error->all(FLERR, "Fix sph/hydrostatic: gravity vector must not be zero");
  double pb = 0.0;
  for (int iarg = 9; iarg < narg; iarg++) {
    if (strcmp(arg[iarg], "grain") == 0) {
      grain = 1;
    } else if (strcmp(arg[iarg], "background") == 0 && iarg + 1 < narg) {
      pb = utils::numeric(FLERR, arg[++iarg], false, lmp);
      if (pb < 0.0) error->all(FLERR, "Fix sph/hydrostatic: background pressure must be >= 0");
    } else {
      error->all(FLERR, "Fix sph/hydrostatic: unknown keyword {} (expected grain or background pb)", arg[iarg]);
    }
  }
  if (grain && !atom->radius_flag) error->all(FLERR, "Fix sph/hydrostatic grain requires atom attribute radius");
  if (!grain && atom->rho_flag != 1)
    error->all(FLERR, "Fix sph/hydrostatic requires atom attribute density (atom_style sph)");
  column.set(zs, rho0, c0, g);
  column.set_background(pb);
  vector_flag = 1;
  size_vector = 3;
  global_freq = 1;
  extvector = 1;
  ftotal[0] = ftotal[1] = ftotal[2] = 0.0;
}

int FixSPHHydrostatic::setmask()
{
  return POST_FORCE;
}

void FixSPHHydrostatic::init() {}

void FixSPHHydrostatic::setup(int vflag)
{
  post_force(vflag);
}

void FixSPHHydrostatic::post_force(int)
{
  double **x = atom->x;
  double **f = atom->f;
  const int *mask = atom->mask;
  const int *type = atom->type;
  const int nlocal = atom->nlocal;
  const int dim = domain->dimension;
  force_flag = 0;
  ftotal[0] = ftotal[1] = ftotal[2] = 0.0;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    double fmag;
    if (grain) {
      const double r = atom->radius[i];
      double d = column.depth(x[i]) + r;    // submerged height of the sphere
      if (d <= 0.0) continue;
      if (d > 2.0 * r) d = 2.0 * r;
      double vsub;
      if (column.pb > 0.0) {
        vsub = column.weighted_volume(column.depth(x[i]), r, dim);    // int S' dV (quadrature)
      } else if (dim == 3) {
        vsub = PI * d * d * (3.0 * r - d) / 3.0;
      } else {
        const double c = r - d;
        vsub = r * r * acos(c / r) - c * sqrt(fmax(0.0, 2.0 * r * d - d * d));
      }
      fmag = column.density(x[i]) * column.gmag * vsub;
    } else {
      const double s = column.slope(x[i]);
      if (s <= 0.0) continue;
      const double m = atom->rmass_flag ? atom->rmass[i] : atom->mass[type[i]];
      fmag = s * m * column.density(x[i]) * column.gmag / atom->rho[i];
    }
    for (int k = 0; k < 3; k++) {
      f[i][k] += fmag * column.up[k];
      ftotal[k] += fmag * column.up[k];
    }
  }
}

double FixSPHHydrostatic::compute_vector(int n)
{
  if (force_flag == 0) {
    MPI_Allreduce(ftotal, ftotal_all, 3, MPI_DOUBLE, MPI_SUM, world);
    force_flag = 1;
  }
  return ftotal_all[n];
}
