/* ----------------------------------------------------------------------
   lmpsed plugin: compute grain/profile

   The solid fraction and the solid velocity of the grains of the group on
   nbins horizontal slabs lo + [k, k+1) dz of the vertical (y in 2D, z in
   3D), coarse-grained by the exact volume each grain has in each slab:

     phi_k = sum_i V_ik / (A dz),   u_k = sum_i V_ik v_i / sum_i V_ik

   V_ik the volume of sphere i (3D) or the area of disc i (2D, per unit
   depth) between the slab's planes, A the box's horizontal extent
   (Lx Ly in 3D, Lx in 2D: the slab volume of a flume periodic across the
   flow). Each rank adds its owned grains; the sums are added over the
   ranks with MPI_Allreduce. Global array: one row per slab, columns
   z_centre phi u_x u_vertical n_centres V_solid.
------------------------------------------------------------------------- */

#include "compute_grain_profile.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "memory.h"
#include "update.h"
#include "utils.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;

static const char *usage = "compute ID group grain/profile y|z lo hi nbins";

ComputeGrainProfile::ComputeGrainProfile(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), sums(nullptr), sumall(nullptr)
{
  if (narg != 7) error->all(FLERR, "Illegal compute grain/profile command: {}", usage);
  if (!atom->radius_flag) error->all(FLERR, "Compute grain/profile needs atom attribute radius");
  int dim = domain->dimension;
  if (strcmp(arg[3], "y") == 0)
    axis = 1;
  else if (strcmp(arg[3], "z") == 0)
    axis = 2;
  else
    error->all(FLERR, "Compute grain/profile: axis must be y or z, not {}", arg[3]);
  if (dim == 2 && axis != 1) error->all(FLERR, "Compute grain/profile: the vertical of a 2D run is y");
  lo = utils::numeric(FLERR, arg[4], false, lmp);
  hi = utils::numeric(FLERR, arg[5], false, lmp);
  nbins = utils::inumeric(FLERR, arg[6], false, lmp);
  if (!(hi > lo)) error->all(FLERR, "Compute grain/profile: hi = {} must exceed lo = {}", hi, lo);
  if (nbins < 1) error->all(FLERR, "Compute grain/profile: nbins = {} must be >= 1", nbins);
  dz = (hi - lo) / nbins;

  array_flag = 1;
  size_array_rows = nbins;
  size_array_cols = NCOL;
  size_array_rows_variable = 0;
  extarray = 0;
  memory->create(array, nbins, NCOL, "grain/profile:array");
  memory->create(sums, NSUM * nbins, "grain/profile:sums");
  memory->create(sumall, NSUM * nbins, "grain/profile:sumall");
  for (int k = 0; k < nbins; k++) {
    for (int c = 0; c < NCOL; c++) array[k][c] = 0.0;
    array[k][0] = lo + (k + 0.5) * dz;
  }
}

ComputeGrainProfile::~ComputeGrainProfile()
{
  memory->destroy(array);
  memory->destroy(sums);
  memory->destroy(sumall);
}

double ComputeGrainProfile::slice(double r, double a, double b, int dim)
{
  a = std::fmax(a, -r);
  b = std::fmin(b, r);
  if (b <= a) return 0.0;
  if (dim == 3) return M_PI * (r * r * (b - a) - (b * b * b - a * a * a) / 3.0);
  // disc: the antiderivative of 2 sqrt(r^2 - u^2)
  auto F = [r](double u) {
    double s = u / r;
    s = std::fmax(-1.0, std::fmin(1.0, s));
    return u * std::sqrt(std::fmax(r * r - u * u, 0.0)) + r * r * std::asin(s);
  };
  return F(b) - F(a);
}

void ComputeGrainProfile::compute_array()
{
  invoked_array = update->ntimestep;
  int dim = domain->dimension;
  double **x = atom->x, **v = atom->v;
  double *radius = atom->radius;
  int *mask = atom->mask;
  int nlocal = atom->nlocal;
  for (int i = 0; i < NSUM * nbins; i++) sums[i] = 0.0;

  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    double r = radius[i], c = x[i][axis];
    int k0 = (int) std::floor((c - r - lo) / dz), k1 = (int) std::floor((c + r - lo) / dz);
    if (k0 < 0) k0 = 0;
    if (k1 > nbins - 1) k1 = nbins - 1;
    for (int k = k0; k <= k1; k++) {
      double a = lo + k * dz - c, b = a + dz;
      double vol = slice(r, a, b, dim);
      if (vol <= 0.0) continue;
      double *s = sums + NSUM * k;
      s[0] += vol;
      s[1] += vol * v[i][0];
      s[2] += vol * v[i][axis];
    }
    int kc = (int) std::floor((c - lo) / dz);
    if (kc >= 0 && kc < nbins) sums[NSUM * kc + 3] += 1.0;
  }
  MPI_Allreduce(sums, sumall, NSUM * nbins, MPI_DOUBLE, MPI_SUM, world);

  double area = domain->xprd * (dim == 3 ? (axis == 2 ? domain->yprd : domain->zprd) : 1.0);
  for (int k = 0; k < nbins; k++) {
    const double *s = sumall + NSUM * k;
    array[k][0] = lo + (k + 0.5) * dz;
    array[k][1] = s[0] / (area * dz);
    array[k][2] = s[0] > 0.0 ? s[1] / s[0] : 0.0;
    array[k][3] = s[0] > 0.0 ? s[2] / s[0] : 0.0;
    array[k][4] = s[3];
    array[k][5] = s[0];
  }
}

double ComputeGrainProfile::memory_usage()
{
  return (double) (NCOL + 2 * NSUM) * nbins * sizeof(double);
}
