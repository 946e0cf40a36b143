/* ----------------------------------------------------------------------
   lmpsed plugin: fix sph/moving

   Boundary particles whose positions and velocities are set by another
   fix (fix rigid for the surface particles of a grain, fix move for a
   moving wall). LAMMPS' SPH pair styles read the velocity estimate vest,
   which only fix sph sets; for atoms integrated by another fix it would
   stay zero, so that the fluid would see a moving body as a fixed one
   (no relative velocity in the artificial viscosity and in the continuity
   equation). This fix
     - integrates density and internal energy in two half steps, as fix
       sph/stationary does (d rho/dt from the continuity equation, 4.14),
     - sets vest = v after the positions are updated (post_integrate),
       before the ghost atoms are communicated, and at set-up.
   Define it after the fix that moves the atoms and before
   fix sph/vestsync (which sends vest to the ghosts at set-up).
------------------------------------------------------------------------- */

#include "fix_sph_moving.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "memory.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

FixSPHMoving::FixSPHMoving(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), dtf(0.0), extrapolate(0), noslip(0), hydro(0), zs(0.0), pback(0.0), fluidbit(0), rho0(0.0), B(0.0), cut(0.0),
    list(nullptr), sums(nullptr), vwall(nullptr), nmax(0), pairs_build(-1)
{
  gvec[0] = gvec[1] = gvec[2] = 0.0;
  if ((atom->esph_flag != 1) || (atom->rho_flag != 1) || (atom->vest_flag != 1))
    error->all(FLERR, "Fix sph/moving requires atom attributes esph, rho and vest (atom_style sph)");
  if (narg == 3) {
    extrapolate = 0;
  } else if (narg >= 11 && strcmp(arg[3], "extrapolate") == 0) {
    extrapolate = 1;
    for (int iarg = 11; iarg < narg; iarg++) {
      if (strcmp(arg[iarg], "noslip") == 0) {
        noslip = 1;
        if (iarg + 1 < narg && strcmp(arg[iarg + 1], "viscous") == 0) {
          noslip = 2;    // mirrored velocity for pair sph/noslip only; vest stays the body's
          iarg++;
        }
      } else if (strcmp(arg[iarg], "hydro") == 0) {
        if (iarg + 1 >= narg) error->all(FLERR, "Fix sph/moving extrapolate: hydro needs the surface level zs");
        hydro = 1;
        zs = utils::numeric(FLERR, arg[++iarg], false, lmp);
      } else if (strcmp(arg[iarg], "background") == 0) {
        if (iarg + 1 >= narg) error->all(FLERR, "Fix sph/moving extrapolate: background needs the pressure pb");
        pback = utils::numeric(FLERR, arg[++iarg], false, lmp);
        if (pback < 0.0) error->all(FLERR, "Fix sph/moving extrapolate: background pressure must be >= 0");
      } else {
        error->all(FLERR, "Fix sph/moving extrapolate: unknown keyword {} (expected noslip [viscous], hydro zs or background pb)",
                   arg[iarg]);
      }
    }
    const int ig = group->find(arg[4]);
    if (ig < 0) error->all(FLERR, "Fix sph/moving: fluid group {} does not exist", arg[4]);
    fluidbit = group->bitmask[ig];
    rho0 = utils::numeric(FLERR, arg[5], false, lmp);
    const double c0 = utils::numeric(FLERR, arg[6], false, lmp);
    cut = utils::numeric(FLERR, arg[7], false, lmp);
    for (int k = 0; k < 3; k++) gvec[k] = utils::numeric(FLERR, arg[8 + k], false, lmp);
    if (rho0 <= 0.0 || c0 <= 0.0 || cut <= 0.0)
      error->all(FLERR, "Fix sph/moving extrapolate: rho0, c0 and H must be > 0");
    B = c0 * c0 * rho0 / 7.0;
    if (pback > 0.0 && !hydro) error->all(FLERR, "Fix sph/moving extrapolate: background needs hydro zs");
    if (hydro) {
      column.set(zs, rho0, c0, gvec);
      column.set_background(pback);
    }
    comm_forward = (noslip == 2) ? 7 : 4;    // rho and vest (and vwall)
    comm_reverse = NSUM;
  } else {
    error->all(FLERR, "Illegal fix sph/moving command: fix ID group sph/moving "
                      "[extrapolate fluid-group rho0 c0 H gx gy gz [noslip [viscous]] [hydro zs [background pb]]]");
  }
  time_integrate = 0;    // positions are integrated by another fix
}

FixSPHMoving::~FixSPHMoving()
{
  memory->destroy(sums);
  memory->destroy(vwall);
}

int FixSPHMoving::setmask()
{
  return INITIAL_INTEGRATE | POST_INTEGRATE | FINAL_INTEGRATE | PRE_FORCE;
}

void FixSPHMoving::init()
{
  dtf = 0.5 * update->dt * force->ftm2v;
  if (extrapolate) {
    if (!force->pair) error->all(FLERR, "Fix sph/moving extrapolate requires a pair style");
    if (cut > force->pair->cutforce + neighbor->skin)
      error->all(FLERR, "Fix sph/moving: H = {} exceeds the neighbour list cut-off {}", cut,
                 force->pair->cutforce + neighbor->skin);
    neighbor->add_request(this);    // half list (shared with the pair style's)
  }
}

void FixSPHMoving::init_list(int, NeighList *ptr)
{
  list = ptr;
}

void FixSPHMoving::pre_force(int)
{
  if (extrapolate) extrapolate_density();
}

void FixSPHMoving::collect_pairs()
{
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  const int inum = list->inum;
  int *ilist = list->ilist;
  int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  pairs.clear();
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int ib = mask[i] & groupbit, ifl = mask[i] & fluidbit;
    if (!ib && !ifl) continue;
    int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      if (ib && (mask[j] & fluidbit)) {
        pairs.push_back(i);
        pairs.push_back(j);
      } else if (ifl && (mask[j] & groupbit)) {
        if (!newton_pair && j >= nlocal) continue;    // the owner of j sees this pair too
        pairs.push_back(j);
        pairs.push_back(i);
      }
    }
  }
  pairs_build = neighbor->ncalls;
}

void FixSPHMoving::extrapolate_density()
{
  // sums over the fluid neighbours of each of the group's atoms, from a half list: a pair is seen once
  // (with newton on possibly on the processor that holds the atom as a ghost), so the sums are
  // accumulated for owned and ghost atoms and the ghosts' parts are sent back to their owners
  if (atom->nmax > nmax) {
    nmax = atom->nmax;
    memory->destroy(sums);
    memory->create(sums, nmax, NSUM, "sph/moving:sums");
    if (noslip == 2) {
      memory->destroy(vwall);
      memory->create(vwall, nmax, 3, "sph/moving:vwall");
    }
  }
  double **x = atom->x;
  double *rho = atom->rho;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const int newton_pair = force->newton_pair;
  const double cutsq = cut * cut;
  if (nall > 0) memset(&sums[0][0], 0, sizeof(double) * NSUM * nall);
  double **vest = atom->vest;

  // the pairs of a surface atom and a fluid atom change only when the list is rebuilt: collected then, in
  // the list's order (the sums add up in the same order as a scan of the whole list would)
  if (neighbor->ncalls != pairs_build) collect_pairs();
  const int npairs = static_cast<int>(pairs.size()) / 2;
  for (int k = 0; k < npairs; k++) {
    const int b = pairs[2 * k], f = pairs[2 * k + 1];
    const double dx = x[b][0] - x[f][0];
    const double dy = x[b][1] - x[f][1];
    const double dz = x[b][2] - x[f][2];
    const double rsq = dx * dx + dy * dy + dz * dz;
    if (rsq >= cutsq) continue;
    const double q = sqrt(rsq) / cut;
    const double u = 1.0 - q;
    const double w = (1.0 + 3.0 * q) * u * u * u;    // Lucy kernel; its norm cancels
    const double r = rho[f] / rho0;
    const double r2 = r * r;
    const double pf = B * (r2 * r2 * r2 * r - 1.0);
    sums[b][0] += w;
    if (hydro) {
      // the pressure without its hydrostatic part, which has no gradient term (pair sph/split)
      sums[b][1] += (pf - column.removed(x[f])) * w;
    } else {
      sums[b][1] += pf * w;
      sums[b][2] += rho[f] * (gvec[0] * dx + gvec[1] * dy + gvec[2] * dz) * w;
    }
    sums[b][3] += vest[f][0] * w;
    sums[b][4] += vest[f][1] * w;
    sums[b][5] += vest[f][2] * w;
  }
  if (newton_pair) comm->reverse_comm(this);
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    double p = (sums[i][0] > 0.0) ? (sums[i][1] + sums[i][2]) / sums[i][0] : 0.0;
    if (hydro) p += column.removed(x[i]);
    if (p < 0.0) p = 0.0;
    rho[i] = rho0 * pow(p / B + 1.0, 1.0 / 7.0);
    // noslip: the velocity the fluid sees is the body's mirrored about the surface, 2 v_b - <v_f>
    // (Adami et al. 2012, eq. 23), so that the viscous term drives the fluid at the surface to the body's velocity
    // (noslip viscous: kept apart for pair sph/noslip, and vest stays the body's velocity for the continuity term)
    double *vt = (noslip == 2) ? vwall[i] : vest[i];
    if (noslip && sums[i][0] > 0.0)
      for (int k = 0; k < 3; k++) vt[k] = 2.0 * atom->v[i][k] - sums[i][3 + k] / sums[i][0];
    else if (noslip == 2)
      for (int k = 0; k < 3; k++) vt[k] = vest[i][k];    // no fluid in reach: the body's own
  }
  comm->forward_comm(this);
}

int FixSPHMoving::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  const int last = first + n;
  for (int i = first; i < last; i++)
    for (int k = 0; k < NSUM; k++) buf[m++] = sums[i][k];
  return m;
}

void FixSPHMoving::unpack_reverse_comm(int n, int *list_, double *buf)
{
  int m = 0;
  for (int i = 0; i < n; i++) {
    const int j = list_[i];
    for (int k = 0; k < NSUM; k++) sums[j][k] += buf[m++];
  }
}

double FixSPHMoving::memory_usage()
{
  return (double) (NSUM + (noslip == 2 ? 3 : 0)) * nmax * sizeof(double);
}

// pair sph/noslip reads the mirrored wall velocities (owned and ghost atoms, valid after pre_force)
void *FixSPHMoving::extract(const char *name, int &dim)
{
  if (strcmp(name, "vwall") == 0 && noslip == 2) {
    dim = 2;
    return (void *) vwall;
  }
  return nullptr;
}

int FixSPHMoving::pack_forward_comm(int n, int *list_, double *buf, int, int *)
{
  double *rho = atom->rho;
  double **vest = atom->vest;
  int m = 0;
  for (int i = 0; i < n; i++) {
    const int j = list_[i];
    buf[m++] = rho[j];
    buf[m++] = vest[j][0];
    buf[m++] = vest[j][1];
    buf[m++] = vest[j][2];
    if (noslip == 2) {
      buf[m++] = vwall[j][0];
      buf[m++] = vwall[j][1];
      buf[m++] = vwall[j][2];
    }
  }
  return m;
}

void FixSPHMoving::unpack_forward_comm(int n, int first, double *buf)
{
  double *rho = atom->rho;
  double **vest = atom->vest;
  int m = 0;
  for (int i = first; i < first + n; i++) {
    rho[i] = buf[m++];
    vest[i][0] = buf[m++];
    vest[i][1] = buf[m++];
    vest[i][2] = buf[m++];
    if (noslip == 2) {
      vwall[i][0] = buf[m++];
      vwall[i][1] = buf[m++];
      vwall[i][2] = buf[m++];
    }
  }
}

void FixSPHMoving::reset_dt()
{
  dtf = 0.5 * update->dt * force->ftm2v;
}

void FixSPHMoving::copy_velocity()
{
  double **v = atom->v;
  double **vest = atom->vest;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++)
    if (mask[i] & groupbit) {
      vest[i][0] = v[i][0];
      vest[i][1] = v[i][1];
      vest[i][2] = v[i][2];
    }
}

void FixSPHMoving::setup_pre_force(int)
{
  copy_velocity();
  if (extrapolate) extrapolate_density();
}

void FixSPHMoving::initial_integrate(int)
{
  half_step_density();
}

void FixSPHMoving::post_integrate()
{
  copy_velocity();
}

void FixSPHMoving::final_integrate()
{
  half_step_density();
}

// continuity mode: half a step of d rho/dt and d e/dt (as fix sph/stationary); nothing when extrapolating
void FixSPHMoving::half_step_density()
{
  if (extrapolate) return;
  double *rho = atom->rho, *drho = atom->drho, *esph = atom->esph, *desph = atom->desph;
  const int *mask = atom->mask;
  int nlocal = atom->nlocal;
  if (igroup == atom->firstgroup) nlocal = atom->nfirst;
  for (int i = 0; i < nlocal; i++)
    if (mask[i] & groupbit) {
      esph[i] += dtf * desph[i];
      rho[i] += dtf * drho[i];
    }
}
