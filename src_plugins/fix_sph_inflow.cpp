/* ----------------------------------------------------------------------
   lmpsed plugin: fix sph/inflow

   Open inflow boundary of weakly compressible SPH (an inlet buffer as in
   Lastiwka, Basa & Quinlan 2009 / Federico et al. 2012): the group holds
   the buffer atoms, a lattice of SPH atoms of their own type Tb filling
   the slab X0 - L <= x_axis < X0 upstream of the inlet plane. This fix
   alone integrates them: each step v = vest = u(x), x += u dt, rho and
   esph keep their values (f, drho, desph are zeroed after the forces).
   A buffer atom with x_axis >= X0 is released into the fluid (type Tf,
   the release groups' bits, not the fix group) and replaced by a new
   buffer atom at x - L e_axis with its velocity, rho, esph, cv, rmass:
   every atom of a row moves with the row's velocity, so the new atom
   fills exactly the vacancy at the upstream end of the row.

   Timing: initial_integrate marks that an owned buffer atom has crossed,
   end_of_step reduces the mark over the ranks (one MPI_Allreduce) and
   forces a reneighbor on the next step, whose pre_exchange releases every
   buffer atom then past X0 and creates their replacements: the new atoms'
   data is gathered on all ranks (MPI_Allgatherv), sorted by the released
   atom's ID, and each rank creates those inside its sub-domain (periodic
   coordinates remapped first, as fix deposit decides ownership); new IDs
   are max ID + 1, + 2, ... in that order, so that they do not depend on
   the number of ranks. natoms is incremented by exactly the number
   created (the count is checked over all ranks), the atom map rebuilt.
   setup() repeats the crossing check, so that a run resumed from a
   restart file releases on the same step as the uninterrupted run.

   AtomVec: atom_vec.h is not among the headers of the lammps wheel. The
   two members used (create_atom, copy) are called non-virtually through
   their exported symbols; in this LAMMPS build (no KOKKOS) no atom style
   overrides them, so this is the virtual call (checked with nm).
------------------------------------------------------------------------- */

#include "fix_sph_inflow.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "group.h"
#include "modify.h"
#include "update.h"

#include "atom_vec_calls.h"
#include "restart_common.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>


using namespace LAMMPS_NS;
using namespace FixConst;

namespace {
// per new atom: released ID, x (3), v (3), rho, esph, cv, rmass, image, buffer type, buffer mask
constexpr int WIDTH = 14;

int parse_axis(const char *s)
{
  if (strcmp(s, "x") == 0) return 0;
  if (strcmp(s, "y") == 0) return 1;
  if (strcmp(s, "z") == 0) return 2;
  return -1;
}
}    // namespace

FixSPHInflow::FixSPHInflow(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), fluid_type(0), axis(-1), plane(0.0), length(-1.0), pcoord(-1), releasebits(0),
    crossed(0), pending(0), nreleased(0.0), mreleased(0.0)
{
  const char *usage = "fix ID group sph/inflow Tf axis x|y|z plane X0 length L velocity ux uy uz "
                      "[profile coord n c1 s1 ... cn sn] release N g1 ... gN";
  if (narg < 4) error->all(FLERR, "Illegal fix sph/inflow command: {}", usage);
  if (igroup == 0) error->all(FLERR, "Fix sph/inflow: the group must be the buffer atoms, not all");
  fluid_type = utils::inumeric(FLERR, arg[3], false, lmp);
  if (fluid_type < 1 || fluid_type > atom->ntypes) error->all(FLERR, "Fix sph/inflow: invalid fluid type");
  int have_plane = 0, have_vel = 0, have_release = 0;
  uvec[0] = uvec[1] = uvec[2] = 0.0;
  int iarg = 4;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "axis") == 0) {
      if (iarg + 2 > narg) error->all(FLERR, "Illegal fix sph/inflow command: {}", usage);
      axis = parse_axis(arg[iarg + 1]);
      if (axis < 0) error->all(FLERR, "Fix sph/inflow: axis must be x, y or z");
      iarg += 2;
    } else if (strcmp(arg[iarg], "plane") == 0) {
      if (iarg + 2 > narg) error->all(FLERR, "Illegal fix sph/inflow command: {}", usage);
      plane = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      have_plane = 1;
      iarg += 2;
    } else if (strcmp(arg[iarg], "length") == 0) {
      if (iarg + 2 > narg) error->all(FLERR, "Illegal fix sph/inflow command: {}", usage);
      length = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (length <= 0.0) error->all(FLERR, "Fix sph/inflow: length must be > 0");
      iarg += 2;
    } else if (strcmp(arg[iarg], "velocity") == 0) {
      if (iarg + 4 > narg) error->all(FLERR, "Illegal fix sph/inflow command: {}", usage);
      for (int d = 0; d < 3; d++) uvec[d] = utils::numeric(FLERR, arg[iarg + 1 + d], false, lmp);
      have_vel = 1;
      iarg += 4;
    } else if (strcmp(arg[iarg], "profile") == 0) {
      if (iarg + 3 > narg) error->all(FLERR, "Illegal fix sph/inflow command: {}", usage);
      pcoord = parse_axis(arg[iarg + 1]);
      if (pcoord < 0) error->all(FLERR, "Fix sph/inflow: profile coordinate must be x, y or z");
      const int n = utils::inumeric(FLERR, arg[iarg + 2], false, lmp);
      if (n < 1) error->all(FLERR, "Fix sph/inflow: profile needs at least one node");
      if (iarg + 3 + 2 * n > narg) error->all(FLERR, "Illegal fix sph/inflow command: {}", usage);
      pc.clear();
      ps.clear();
      for (int k = 0; k < n; k++) {
        pc.push_back(utils::numeric(FLERR, arg[iarg + 3 + 2 * k], false, lmp));
        ps.push_back(utils::numeric(FLERR, arg[iarg + 4 + 2 * k], false, lmp));
        if (k > 0 && !(pc[k] > pc[k - 1]))
          error->all(FLERR, "Fix sph/inflow: profile coordinates must increase");
      }
      iarg += 3 + 2 * n;
    } else if (strcmp(arg[iarg], "release") == 0) {
      if (iarg + 2 > narg) error->all(FLERR, "Illegal fix sph/inflow command: {}", usage);
      const int n = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (n < 1 || iarg + 2 + n > narg) error->all(FLERR, "Illegal fix sph/inflow command: {}", usage);
      for (int k = 0; k < n; k++) {
        const int g = group->find(arg[iarg + 2 + k]);
        if (g < 0) error->all(FLERR, "Fix sph/inflow: release group {} does not exist", arg[iarg + 2 + k]);
        if (g == igroup) error->all(FLERR, "Fix sph/inflow: a release group cannot be the buffer group");
        releasebits |= group->bitmask[g];
      }
      have_release = 1;
      iarg += 2 + n;
    } else
      error->all(FLERR, "Illegal fix sph/inflow keyword {}: {}", arg[iarg], usage);
  }
  if (axis < 0 || !have_plane || length <= 0.0 || !have_vel || !have_release)
    error->all(FLERR, "Fix sph/inflow: axis, plane, length, velocity and release are required: {}", usage);
  if (pcoord == axis)
    error->all(FLERR, "Fix sph/inflow: the profile coordinate must be transverse to the axis");
  if (uvec[axis] <= 0.0) error->all(FLERR, "Fix sph/inflow: the velocity must point in +axis direction");
  if (!atom->rho_flag || !atom->esph_flag || !atom->vest_flag || !atom->cv_flag || !atom->rmass_flag ||
      !atom->radius_flag || !atom->omega_flag)
    error->all(FLERR, "Fix sph/inflow needs atom_style hybrid sphere sph");
  if (!atom->tag_enable) error->all(FLERR, "Fix sph/inflow needs atom IDs");
  if (atom->molecular != Atom::ATOMIC) error->all(FLERR, "Fix sph/inflow needs an atomic system");
  if (domain->triclinic) error->all(FLERR, "Fix sph/inflow does not support a triclinic box");

  time_integrate = 1;
  vector_flag = 1;
  size_vector = 3;
  global_freq = 1;
  extvector = 1;
  restart_global = 1;
  force_reneighbor = 1;
  next_reneighbor = -1;
}

int FixSPHInflow::setmask()
{
  return INITIAL_INTEGRATE | POST_FORCE | PRE_EXCHANGE | END_OF_STEP;
}

void FixSPHInflow::init()
{
  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "Fix sph/inflow does not support run_style respa");
  if (atom->mass && !atom->mass_setflag[fluid_type])
    error->all(FLERR, "Fix sph/inflow: the mass of the fluid type {} is not set", fluid_type);
}

/* ----------------------------------------------------------------------
   u(x) = (ux, uy, uz) s(x_coord), s piecewise linear through (c_k, s_k),
   constant beyond the first and the last node
------------------------------------------------------------------------- */

void FixSPHInflow::velocity_at(const double *x, double *u) const
{
  double s = 1.0;
  if (pcoord >= 0) {
    const double c = x[pcoord];
    const int n = (int) pc.size();
    if (c <= pc[0])
      s = ps[0];
    else if (c >= pc[n - 1])
      s = ps[n - 1];
    else {
      int k = (int) (std::upper_bound(pc.begin(), pc.end(), c) - pc.begin());    // pc[k-1] <= c < pc[k]
      const double t = (c - pc[k - 1]) / (pc[k] - pc[k - 1]);
      s = ps[k - 1] + t * (ps[k] - ps[k - 1]);
    }
  }
  u[0] = uvec[0] * s;
  u[1] = uvec[1] * s;
  u[2] = uvec[2] * s;
}

int FixSPHInflow::check_crossed()
{
  const double *const *x = atom->x;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  int flag = 0;
  for (int i = 0; i < nlocal; i++)
    if ((mask[i] & groupbit) && x[i][axis] >= plane) flag = 1;
  return flag;
}

/* ----------------------------------------------------------------------
   before the set-up forces: v = vest = u (the pair styles read vest; the
   data file's or the restart file's velocities of buffer atoms are not used)
------------------------------------------------------------------------- */

void FixSPHInflow::setup_pre_exchange()
{
  double **x = atom->x;
  double **v = atom->v;
  double **vest = atom->vest;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  double u[3];
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    velocity_at(x[i], u);
    for (int d = 0; d < 3; d++) v[i][d] = vest[i][d] = u[d];
  }
}

/* ----------------------------------------------------------------------
   set-up: the state is that of the end of the last step (also after
   read_restart): force the release on the next step as end_of_step would
------------------------------------------------------------------------- */

void FixSPHInflow::setup(int /*vflag*/)
{
  post_force(0);
  crossed = check_crossed();
  int any = 0;
  MPI_Allreduce(&crossed, &any, 1, MPI_INT, MPI_MAX, world);
  pending = any;
  if (any) next_reneighbor = update->ntimestep + 1;
}

void FixSPHInflow::initial_integrate(int /*vflag*/)
{
  double **x = atom->x;
  double **v = atom->v;
  double **vest = atom->vest;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const double dt = update->dt;
  double u[3];
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    velocity_at(x[i], u);
    for (int d = 0; d < 3; d++) {
      v[i][d] = vest[i][d] = u[d];
      x[i][d] += dt * u[d];
    }
    if (x[i][axis] >= plane) crossed = 1;
  }
}

void FixSPHInflow::post_force(int /*vflag*/)
{
  double **f = atom->f;
  double *drho = atom->drho;
  double *desph = atom->desph;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    f[i][0] = f[i][1] = f[i][2] = 0.0;
    drho[i] = desph[i] = 0.0;
  }
}

void FixSPHInflow::end_of_step()
{
  int any = 0;
  MPI_Allreduce(&crossed, &any, 1, MPI_INT, MPI_MAX, world);
  if (any) {
    pending = 1;
    next_reneighbor = update->ntimestep + 1;
  }
}

/* ----------------------------------------------------------------------
   release the buffer atoms past the plane, create their replacements
------------------------------------------------------------------------- */

void FixSPHInflow::pre_exchange()
{
  if (!pending) return;
  pending = 0;
  crossed = 0;

  double **x = atom->x;
  double **v = atom->v;
  int *mask = atom->mask;
  int *type = atom->type;
  tagint *tag = atom->tag;
  imageint *image = atom->image;
  int nlocal = atom->nlocal;

  // the ghost atoms are dropped by the exchange that follows; new atoms are appended after the owned ones and
  // the map is rebuilt from the owned atoms only
  atom->nghost = 0;

  std::vector<double> mine;
  double mloc = 0.0;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit) || x[i][axis] < plane) continue;
    mine.push_back((double) tag[i]);
    for (int d = 0; d < 3; d++) mine.push_back(x[i][d] - (d == axis ? length : 0.0));
    for (int d = 0; d < 3; d++) mine.push_back(v[i][d]);
    mine.push_back(atom->rho[i]);
    mine.push_back(atom->esph[i]);
    mine.push_back(atom->cv[i]);
    mine.push_back(atom->rmass[i]);
    mine.push_back((double) image[i]);
    mine.push_back((double) type[i]);
    mine.push_back((double) mask[i]);     // the new atom takes the buffer atom's groups
    if (!atom->mass) mloc += atom->rmass[i];
    type[i] = fluid_type;
    // a released atom belongs to the release groups only (and all): none of the buffer's groups stays with it, so
    // that the deck's group commands of a resume (by type) find the same atoms
    mask[i] = 1 | releasebits;
  }

  // gather the new atoms on all ranks
  const int nprocs = comm->nprocs;
  int nmine = (int) mine.size();
  std::vector<int> counts(nprocs), displs(nprocs, 0);
  MPI_Allgather(&nmine, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  for (int p = 1; p < nprocs; p++) displs[p] = displs[p - 1] + counts[p - 1];
  const int nall = displs[nprocs - 1] + counts[nprocs - 1];
  const int nnew = nall / WIDTH;
  if (nnew == 0) return;
  // per-type mass: count x mass, the same on any number of ranks; per-atom mass: summed (round-off may differ)
  double mall = nnew * (atom->mass ? atom->mass[fluid_type] : 0.0);
  if (!atom->mass) MPI_Allreduce(&mloc, &mall, 1, MPI_DOUBLE, MPI_SUM, world);
  std::vector<double> all(nall);
  MPI_Allgatherv(mine.data(), nmine, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, world);

  // the same order, hence the same new IDs, on any number of ranks
  std::vector<int> order(nnew);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&all](int a, int b) { return all[a * WIDTH] < all[b * WIDTH]; });

  tagint maxtag = 0, maxtag_all = 0;
  for (int i = 0; i < nlocal; i++) maxtag = std::max(maxtag, tag[i]);
  MPI_Allreduce(&maxtag, &maxtag_all, 1, MPI_LMP_TAGINT, MPI_MAX, world);
  if ((double) maxtag_all + nnew >= (double) MAXTAGINT) error->all(FLERR, "Fix sph/inflow: new atom IDs too large");

  const double *sublo = domain->sublo;
  const double *subhi = domain->subhi;
  int ncreated = 0;
  for (int k = 0; k < nnew; k++) {
    const double *s = &all[order[k] * WIDTH];
    double coord[3] = {s[1], s[2], s[3]};
    imageint img = (imageint) s[11];
    domain->remap(coord, img);
    int inside = 1;
    for (int d = 0; d < 3 && inside; d++) {
      if (coord[d] >= sublo[d] && coord[d] < subhi[d]) continue;
      if (!domain->periodicity[d]) {    // outside a non-periodic box: the rank at that edge (as fix deposit)
        if (coord[d] >= subhi[d] && subhi[d] == domain->boxhi[d]) continue;
        if (coord[d] < sublo[d] && sublo[d] == domain->boxlo[d]) continue;
      }
      inside = 0;
    }
    if (!inside) continue;
    atom->avec->create_atom((int) s[12], coord);
    const int n = atom->nlocal - 1;
    atom->tag[n] = maxtag_all + 1 + k;
    atom->mask[n] = (int) s[13];
    atom->image[n] = img;
    for (int d = 0; d < 3; d++) {
      atom->v[n][d] = atom->vest[n][d] = s[4 + d];
      atom->f[n][d] = 0.0;
      atom->omega[n][d] = 0.0;
      if (atom->torque) atom->torque[n][d] = 0.0;
    }
    atom->rho[n] = s[7];
    atom->esph[n] = s[8];
    atom->cv[n] = s[9];
    atom->rmass[n] = s[10];
    atom->radius[n] = 0.0;
    atom->drho[n] = atom->desph[n] = 0.0;
    modify->create_attribute(n);
    ncreated++;
  }

  int ncreated_all = 0;
  MPI_Allreduce(&ncreated, &ncreated_all, 1, MPI_INT, MPI_SUM, world);
  if (ncreated_all != nnew)
    error->all(FLERR, "Fix sph/inflow: {} of {} new buffer atoms were created (outside the box?)", ncreated_all,
               nnew);
  atom->natoms += nnew;
  if (atom->map_style != Atom::MAP_NONE) {
    atom->map_init();
    atom->map_set();
  }
  nreleased += nnew;
  mreleased += mall;
}

/* ---------------------------------------------------------------------- */

double FixSPHInflow::compute_vector(int n)
{
  if (n == 0) return nreleased;
  if (n == 1) return mreleased;
  return (double) group->count(igroup);
}

void FixSPHInflow::write_restart(FILE *fp)
{
  const double list[2] = {nreleased, mreleased};
  restart_common::write_global(comm, fp, list, 2);
}

void FixSPHInflow::restart(char *buf)
{
  const auto *list = (const double *) buf;
  nreleased = list[0];
  mreleased = list[1];
}
