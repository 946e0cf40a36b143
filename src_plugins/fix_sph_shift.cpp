/* ----------------------------------------------------------------------
   lmpsed plugin: fix sph/shift

   Particle shifting (Lind, Xu, Stansby & Rogers 2012, J. Comput. Phys.
   231, 1499-1523; the anti-clumping factor of Monaghan 2000, as in
   Lind et al. eq. 10): each step every particle of the group is moved by

     dr_i = -D grad C_i,   D = A (H/2) U dt,
     grad C_i = sum_j V_j [1 + R (W_ij / W(ds))^4] grad_i W_ij,
     V_j = m_j / rho_j,  R = 0.2,

   (H the Lucy kernel support, H/2 the smoothing length of Lind et al.;
   U the group's largest speed at that step, or a fixed value), i.e. down
   the gradient of the particle concentration, towards a uniform
   arrangement. The sum runs over the neighbours in the support group
   (water, walls, a grain's surface particles: everything that fills the
   kernel). Free surface: a particle whose kernel sum
   lambda_i = sum_j V_j W_ij (self included) is below lambda_s is a
   surface particle and is not shifted; a particle with a surface particle
   within H is shifted only along the surface: the component of dr_i
   along n_i (the direction from it to its surface neighbours, weighted
   by W) is removed. |dr_i| is capped at cap * ds.

   Hook into fix sph as fix sph/xsph: dr is evaluated in post_force of
   step n from x^n (the state of that step's pair forces) and added to x
   in initial_integrate of step n+1. v, vest and rho are not changed.

   Restart: dr^n of the owned atoms (and the statistics of the last
   evaluation) are written; after read_restart the first set-up uses them
   instead of evaluating dr again from the set-up's state (full-step
   velocities instead of those of step n's forces), so that step n+1 moves
   the atoms as without the restart.
------------------------------------------------------------------------- */

#include "fix_sph_shift.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair.h"
#include "update.h"

#include "sph_common.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

using namespace LAMMPS_NS;
using namespace FixConst;

using sph_common::lucy_w;
using sph_common::lucy_w_r;
using sph_common::lucy_wfd;

static constexpr double ANTICLUMP_R = 0.2;   // Lind et al. (2012), after Monaghan (2000)

/* ---------------------------------------------------------------------- */

FixSPHShift::FixSPHShift(LAMMPS *lmp, int narg, char **arg) :
    FixCarriedState(lmp, narg, arg), dr(nullptr), lambda(nullptr), gradc(nullptr), nsum(nullptr), list(nullptr),
    valid(0), grow_registered(0)
{
  if (atom->rho_flag != 1)
    error->all(FLERR, "Fix sph/shift requires atom attribute density, e.g. in atom_style sph");
  if (narg < 7)
    error->all(FLERR, "Illegal fix sph/shift command: fix ID group sph/shift A H ds support-group "
               "[surface lambda_s] [cap c] [velocity U]");
  coeff = utils::numeric(FLERR, arg[3], false, lmp);
  cut = utils::numeric(FLERR, arg[4], false, lmp);
  spacing = utils::numeric(FLERR, arg[5], false, lmp);
  const int igroup2 = group->find(arg[6]);
  if (igroup2 < 0) error->all(FLERR, "Fix sph/shift: support group {} does not exist", arg[6]);
  support_bit = group->bitmask[igroup2];
  lambda_s = 0.95;
  cap = 0.05;
  uref = -1.0;
  pair_sums = 0;
  pair_count = 0.0;
  sums = nullptr;
  for (int iarg = 7; iarg < narg; iarg += 2) {
    if (iarg + 1 >= narg) error->all(FLERR, "Illegal fix sph/shift command: {} needs a value", arg[iarg]);
    if (strcmp(arg[iarg], "sums") == 0) {
      if (strcmp(arg[iarg + 1], "pair") == 0) pair_sums = 1;
      else if (strcmp(arg[iarg + 1], "own") == 0) pair_sums = 0;
      else error->all(FLERR, "Illegal fix sph/shift command: sums own | pair, not {}", arg[iarg + 1]);
      continue;
    }
    const double val = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    if (strcmp(arg[iarg], "surface") == 0) lambda_s = val;
    else if (strcmp(arg[iarg], "cap") == 0) cap = val;
    else if (strcmp(arg[iarg], "velocity") == 0) uref = val;
    else error->all(FLERR, "Illegal fix sph/shift keyword {}", arg[iarg]);
  }
  if (coeff < 0.0 || cut <= 0.0 || spacing <= 0.0 || spacing >= cut)
    error->all(FLERR, "Illegal fix sph/shift command: need A >= 0, H > 0 and 0 < ds < H");
  if (lambda_s <= 0.0 || lambda_s > 1.0 || cap <= 0.0)
    error->all(FLERR, "Illegal fix sph/shift command: need 0 < lambda_s <= 1 and cap > 0");
  nmax = 0;
  ready = 0;
  dtv = 0.0;
  for (double &l : last) l = 0.0;
  vector_flag = 1;
  size_vector = 4;
  global_freq = 1;
  extvector = 0;
  comm_forward = 1;
  comm_reverse = 4;
  revmode = 0;
  restart_global = 1;
  restart_peratom = 1;
  saved.width = 3;
  // GROW only carries values read from a restart file to the first set-up, which drops it (a fix defined
  // after the first run gets no restart data); registered here, where Atom finds this fix's index
  atom->add_callback(Atom::RESTART);
  atom->add_callback(Atom::GROW);
  grow_registered = 1;
}

FixSPHShift::~FixSPHShift()
{
  if (modify->get_fix_by_id(id)) {
    atom->delete_callback(id, Atom::RESTART);
    if (grow_registered) atom->delete_callback(id, Atom::GROW);
  }
  saved.destroy(memory);
  memory->destroy(dr);
  memory->destroy(lambda);
  memory->destroy(gradc);
  memory->destroy(nsum);
}

int FixSPHShift::setmask()
{
  int mask = 0;
  mask |= INITIAL_INTEGRATE;
  mask |= POST_FORCE;
  if (pair_sums) mask |= PRE_FORCE;
  return mask;
}


/* ---------------------------------------------------------------------- */

void FixSPHShift::init()
{
  valid = 0;    // init() may be followed by atom migration (write_restart without noinit)
  dtv = update->dt;
  if (!force->pair) error->all(FLERR, "Fix sph/shift requires a pair style");
  if (cut > force->pair->cutforce + neighbor->skin)
    error->all(FLERR, "Fix sph/shift: H = {} exceeds the neighbour list cut-off {}", cut,
               force->pair->cutforce + neighbor->skin);
  neighbor->add_request(this);    // half list (the pair style's, where it is the same)
  if (pair_sums) {
    // the pair style's ShiftSums (its lifetime: a pair style redefined is found again at the next init)
    Pair *p = force->pair_match("sph/taitwater/delta", 1, 0);
    int dim = 0;
    sums = p ? (sph_common::ShiftSums *) p->extract("shift_sums", dim) : nullptr;
    if (!sums)
      error->all(FLERR, "Fix sph/shift sums pair needs one pair style sph/taitwater/delta (alone or in "
                 "hybrid/overlay)");
    sums->active = 0;
    sums->groupbit = groupbit;    // what does not change during a run, once
    sums->supportbit = support_bit;
    kernel_constants(*sums);
  }
}

void FixSPHShift::init_list(int /*id*/, NeighList *ptr)
{
  list = ptr;
}

void FixSPHShift::reset_dt()
{
  dtv = update->dt;
}

void FixSPHShift::setup(int vflag)
{
  valid = 1;
  if (grow_registered) {    // the first set-up: values from a restart file are used now or never
    atom->delete_callback(id, Atom::GROW);
    grow_registered = 0;
  }
  if (pair_sums && coeff != 0.0) check_pair_sums();    // evaluates dr (with the fix's own sums)
  else if (!restore) post_force(vflag);
  if (restore) use_saved();
}

/* ----------------------------------------------------------------------
   sums pair, at each set-up: the pair's sums against this fix's own; a
   pair missing from the pair style's list (a type pair without its
   coefficients, another support H, an exclusion) would otherwise go
   unnoticed
------------------------------------------------------------------------- */

void FixSPHShift::check_pair_sums()
{
  evaluate(PAIR);
  const int nlocal = atom->nlocal;
  std::vector<double> lp(nlocal), gp(3 * (size_t) nlocal);
  double gscale = 1.0 / cut;
  for (int i = 0; i < nlocal; i++) {
    lp[i] = lambda[i];
    for (int k = 0; k < 3; k++) {
      gp[3 * i + k] = gradc[i][k];
      gscale = MAX(gscale, fabs(gradc[i][k]));
    }
  }
  evaluate(OWN);
  double dl = 0.0, dg = 0.0;
  for (int i = 0; i < nlocal; i++) {
    dl = MAX(dl, fabs(lambda[i] - lp[i]));
    for (int k = 0; k < 3; k++) dg = MAX(dg, fabs(gradc[i][k] - gp[3 * i + k]));
  }
  double loc[3] = {dl, dg, -gscale}, all[3];
  MPI_Allreduce(loc, all, 3, MPI_DOUBLE, MPI_MAX, world);
  if (all[0] > 1e-9 || all[1] > -1e-9 * all[2])
    error->all(FLERR, "Fix sph/shift sums pair: the pair style's sums differ from the fix's own by {:.3g} "
               "(kernel sum) and {:.3g} 1/m (gradient): its list or its support is not the shift's (H = {}); "
               "use sums own", all[0], all[1], cut);
}

int FixSPHShift::pack_forward_comm(int n, int *list, double *buf, int /*pbc_flag*/, int * /*pbc*/)
{
  int m = 0;
  for (int i = 0; i < n; i++) buf[m++] = lambda[list[i]];
  return m;
}

void FixSPHShift::unpack_forward_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; i++) lambda[i] = buf[m++];
}

int FixSPHShift::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; i++) {
    if (revmode == 0) {
      buf[m++] = lambda[i];
      for (int k = 0; k < 3; k++) buf[m++] = gradc[i][k];
    } else {
      for (int k = 0; k < 4; k++) buf[m++] = nsum[i][k];
    }
  }
  return m;
}

void FixSPHShift::unpack_reverse_comm(int n, int *list, double *buf)
{
  int m = 0;
  for (int ii = 0; ii < n; ii++) {
    const int i = list[ii];
    if (revmode == 0) {
      lambda[i] += buf[m++];
      for (int k = 0; k < 3; k++) gradc[i][k] += buf[m++];
    } else {
      for (int k = 0; k < 3; k++) nsum[i][k] += buf[m++];
      if (buf[m++] > 0.0) nsum[i][3] = 1.0;
    }
  }
}

/* ----------------------------------------------------------------------
   dr of every owned atom in the group, from x and rho of owned and ghosts
------------------------------------------------------------------------- */

void FixSPHShift::post_force(int /*vflag*/)
{
  evaluate(pair_sums ? PAIR : OWN);
}

/* ----------------------------------------------------------------------
   pre_force (sums pair): the arrays zeroed for this step's pair loop,
   which adds the first-pass sums to them (pair sph/taitwater/delta)
------------------------------------------------------------------------- */

void FixSPHShift::pre_force(int /*vflag*/)
{
  if (!pair_sums || coeff == 0.0) return;
  grow_work();
  zero_sums();
  sums->active = 1;
  sums->nmax = nmax;
  sums->lambda = lambda;
  sums->gradc = gradc;
  pair_count = sums->count;
}

void FixSPHShift::setup_pre_force(int vflag)
{
  pre_force(vflag);
}

// the first pass's sums of owned and ghost atoms set to zero
void FixSPHShift::zero_sums()
{
  const int nall = atom->nlocal + atom->nghost;
  for (int i = 0; i < nall; i++) {
    lambda[i] = 0.0;
    gradc[i][0] = gradc[i][1] = gradc[i][2] = 0.0;
  }
}

// the first pass's kernel constants of support H and spacing ds (no division per pair)
void FixSPHShift::kernel_constants(sph_common::ShiftSums &s) const
{
  const int dim = domain->dimension;
  s.icut = 1.0 / cut;
  s.wnorm = lucy_w_r(0.0, cut, dim);
  const double iwds = 1.0 / lucy_w(spacing * spacing, cut, dim);
  s.clump = ANTICLUMP_R * (iwds * iwds) * (iwds * iwds);
}

/* ----------------------------------------------------------------------
   the first pass's sums over the half list, each pair adding to both
   atoms (the ghosts' shares are returned to their owners in finish_sums)
------------------------------------------------------------------------- */

void FixSPHShift::own_sums()
{
  double **x = atom->x;
  double *rho = atom->rho;
  double *mass = atom->mass;
  int *type = atom->type;
  int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const int dim = domain->dimension;
  const double cutsq = cut * cut;
  // the kernel's constant factors once (no division in the pair loop)
  sph_common::ShiftSums terms;
  kernel_constants(terms);
  const double kwfd = lucy_wfd(0.0, cut, dim) / (cut * cut);
  const int newton = force->newton_pair;
  const int inum = list->inum;
  int *ilist = list->ilist;
  int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  zero_sums();
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int gi = mask[i] & groupbit;
    const int si = (mask[i] & support_bit) && rho[i] > 0.0;
    if (!gi && !si) continue;
    const double vi = si ? mass[type[i]] / rho[i] : 0.0;
    const double xi = x[i][0], yi = x[i][1], zi = x[i][2];
    double acc[4] = {0.0, 0.0, 0.0, 0.0};    // i's kernel sum and gradient from its j
    int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const int toi = gi && (mask[j] & support_bit) && rho[j] > 0.0;          // j fills i's kernel
      const int toj = si && (mask[j] & groupbit) && (newton || j < nlocal);    // i fills j's kernel
      if (!toi && !toj) continue;
      const double delx = xi - x[j][0];
      const double dely = yi - x[j][1];
      const double delz = zi - x[j][2];
      const double rsq = delx * delx + dely * dely + delz * delz;
      if (rsq >= cutsq) continue;
      const double r = sqrt(rsq);
      const double uc = cut - r;
      sph_common::shift_pair(terms, toi, toj, r, kwfd * uc * uc, vi, toi ? mass[type[j]] / rho[j] : 0.0, delx, dely,
                             delz, acc, lambda[j], gradc[j]);
    }
    lambda[i] += acc[0];
    gradc[i][0] += acc[1];
    gradc[i][1] += acc[2];
    gradc[i][2] += acc[3];
  }
}

/* ----------------------------------------------------------------------
   the sums completed: ghosts' shares to their owners (newton on), the
   self term, lambda = 1 for atoms outside the group, lambda to the ghosts
------------------------------------------------------------------------- */

void FixSPHShift::finish_sums()
{
  double *rho = atom->rho;
  double *mass = atom->mass;
  int *type = atom->type;
  int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  if (force->newton_pair) {
    revmode = 0;
    comm->reverse_comm(this);
  }
  const double w0 = lucy_w(0.0, cut, domain->dimension);
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) lambda[i] = 1.0;    // not shifted, never a surface particle
    else if (rho[i] > 0.0) lambda[i] += mass[type[i]] / rho[i] * w0;
  }
  comm->forward_comm(this);
}

/* ----------------------------------------------------------------------
   dr of every owned atom in the group, from x and rho of owned and ghosts;
   the first pass's sums from own_sums (OWN) or from the pair's loop (PAIR)
------------------------------------------------------------------------- */

void FixSPHShift::evaluate(int how)
{
  grow_work();
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  if (nlocal > 0) memset(&dr[0][0], 0, sizeof(double) * 3 * nlocal);
  ready = 1;
  for (double &l : last) l = 0.0;
  if (coeff == 0.0) return;

  if (how == PAIR) {
    sums->active = 0;
    if (!(sums->count > pair_count))
      error->all(FLERR, "Fix sph/shift sums pair: pair sph/taitwater/delta did not evaluate the sums in this "
                 "step's force computation");
  } else {
    own_sums();
  }
  finish_sums();

  double **x = atom->x;
  double **v = atom->v;
  int *mask = atom->mask;
  const int dim = domain->dimension;
  const double cutsq = cut * cut;
  const int newton = force->newton_pair;
  const int inum = list->inum;
  int *ilist = list->ilist;
  int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;

  // reference velocity: the group's largest speed (the same on every rank)
  double u = uref;
  if (u < 0.0) {
    double umax = 0.0;
    for (int i = 0; i < nlocal; i++)
      if (mask[i] & groupbit) {
        const double s = v[i][0] * v[i][0] + v[i][1] * v[i][1] + v[i][2] * v[i][2];
        if (s > umax) umax = s;
      }
    MPI_Allreduce(&umax, &u, 1, MPI_DOUBLE, MPI_MAX, world);
    u = sqrt(u);
  }
  const double D = coeff * 0.5 * cut * u * dtv;

  // pass 2: the direction to the surface neighbours (n_i = sum over surface j of W_ij (x_j - x_i)) of
  // the group atoms that are not surface atoms themselves
  if (nall > 0) memset(&nsum[0][0], 0, sizeof(double) * 4 * nall);
  // the surface flags as bytes: the scan below reads one per neighbour, from an array that stays in cache
  surface.resize(nall);
  for (int i = 0; i < nall; i++) surface[i] = lambda[i] < lambda_s;    // only group atoms can be (lambda 1)
  const unsigned char *surf = surface.data();
  mark_near_surface(surf, nall);
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    if (!(mask[i] & groupbit) || !near[i]) continue;    // no surface atom within reach: nothing to add
    const unsigned char surf_i = surf[i];
    int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const unsigned char surf_j = surf[j];
      if (surf_i == surf_j || (surf_i && !newton && j >= nlocal)) continue;
      const double delx = x[j][0] - x[i][0];
      const double dely = x[j][1] - x[i][1];
      const double delz = x[j][2] - x[i][2];
      const double rsq = delx * delx + dely * dely + delz * delz;
      if (rsq >= cutsq) continue;
      const double w = lucy_w(rsq, cut, dim);
      if (surf_j) {    // i near the surface: towards j
        nsum[i][0] += w * delx;
        nsum[i][1] += w * dely;
        nsum[i][2] += w * delz;
        nsum[i][3] = 1.0;
      } else {    // j near the surface: towards i
        nsum[j][0] -= w * delx;
        nsum[j][1] -= w * dely;
        nsum[j][2] -= w * delz;
        nsum[j][3] = 1.0;
      }
    }
  }
  if (newton) {
    revmode = 1;
    comm->reverse_comm(this);
  }

  // the shift, with the free-surface treatment
  const double capd = cap * spacing;
  double nsurf = 0.0, nnear = 0.0, ninner = 0.0, drmax = 0.0;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    if (lambda[i] < lambda_s) {
      nsurf += 1.0;
      continue;
    }
    double d[3] = {-D * gradc[i][0], -D * gradc[i][1], -D * gradc[i][2]};
    if (nsum[i][3] > 0.0) {
      nnear += 1.0;
      double nx = nsum[i][0], ny = nsum[i][1], nz = nsum[i][2];
      const double nn = sqrt(nx * nx + ny * ny + nz * nz);
      if (nn > 0.0) {
        nx /= nn;
        ny /= nn;
        nz /= nn;
        const double dn = d[0] * nx + d[1] * ny + d[2] * nz;
        d[0] -= dn * nx;
        d[1] -= dn * ny;
        d[2] -= dn * nz;
      }
    } else {
      ninner += 1.0;
    }
    if (dim == 2) d[2] = 0.0;
    double s = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (s > capd) {
      const double c = capd / s;
      for (double &dk : d) dk *= c;
      s = capd;
    }
    if (s > drmax) drmax = s;
    dr[i][0] = d[0];
    dr[i][1] = d[1];
    dr[i][2] = d[2];
  }
  double loc[3] = {nsurf, nnear, ninner}, all[3];
  MPI_Allreduce(loc, all, 3, MPI_DOUBLE, MPI_SUM, world);
  MPI_Allreduce(&drmax, &last[0], 1, MPI_DOUBLE, MPI_MAX, world);
  last[1] = all[0];
  last[2] = all[1];
  last[3] = all[2];
}

/* ----------------------------------------------------------------------
   pass 2's filter: near[i] = 1 for the owned atoms that are surface atoms
   or lie in a cell next to a cell holding one (cells at least the kernel
   support wide, so every pair within reach with one surface atom is stored
   under an atom so marked); the other atoms' scans would add nothing
------------------------------------------------------------------------- */

void FixSPHShift::mark_near_surface(const unsigned char *surf, int nall)
{
  double **x = atom->x;
  const int nlocal = atom->nlocal;
  const int dim = domain->dimension;
  near.assign(nlocal, 0);
  double lo[3] = {0.0, 0.0, 0.0}, hi[3] = {0.0, 0.0, 0.0};
  int nsurf = 0;
  for (int i = 0; i < nall; i++) {
    if (!surf[i]) continue;
    if (nsurf++ == 0)
      for (int k = 0; k < 3; k++) lo[k] = hi[k] = x[i][k];
    for (int k = 0; k < 3; k++) {
      lo[k] = std::min(lo[k], x[i][k]);
      hi[k] = std::max(hi[k], x[i][k]);
    }
  }
  if (nsurf == 0) return;
  // the grid covers the surface atoms' box and one cell more on each side (an atom outside it is farther
  // than a cell from every surface atom); cells grow past the support when there would be too many
  double width = cut;
  int n[3];
  bigint ncell;
  for (;;) {
    ncell = 1;
    for (int k = 0; k < 3; k++) {
      n[k] = (k < dim) ? static_cast<int>((hi[k] - lo[k]) / width) + 3 : 1;
      ncell *= n[k];
    }
    if (ncell <= 8 * static_cast<bigint>(nall) + 4096) break;
    width *= 2.0;
  }
  auto cell_of = [&](const double *xi, int *c) {
    for (int k = 0; k < 3; k++) {
      if (k >= dim) {
        c[k] = 0;
        continue;
      }
      const double f = (xi[k] - lo[k]) / width;
      // -1 or n: off the grid (farther than a cell from every surface atom)
      c[k] = (f < -1.0) ? -1 : (f > n[k]) ? n[k] : static_cast<int>(std::floor(f)) + 1;
    }
  };
  cells.assign(ncell, 0);
  const int dz = (dim == 3) ? 1 : 0;
  for (int i = 0; i < nall; i++) {
    if (!surf[i]) continue;
    int c[3];
    cell_of(x[i], c);
    for (int a = c[0] - 1; a <= c[0] + 1; a++)
      for (int b = c[1] - 1; b <= c[1] + 1; b++)
        for (int z = c[2] - dz; z <= c[2] + dz; z++) cells[(static_cast<bigint>(z) * n[1] + b) * n[0] + a] = 1;
  }
  for (int i = 0; i < nlocal; i++) {
    if (surf[i]) {
      near[i] = 1;
      continue;
    }
    int c[3];
    cell_of(x[i], c);
    bool inside = true;
    for (int k = 0; k < 3; k++) inside = inside && c[k] >= 0 && c[k] < n[k];
    near[i] = inside && cells[(static_cast<bigint>(c[2]) * n[1] + c[1]) * n[0] + c[0]];
  }
}

/* ---------------------------------------------------------------------- */

void FixSPHShift::initial_integrate(int /*vflag*/)
{
  if (!ready || coeff == 0.0) return;
  double **x = atom->x;
  int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++) {
    if (mask[i] & groupbit) {
      x[i][0] += dr[i][0];
      x[i][1] += dr[i][1];
      x[i][2] += dr[i][2];
    }
  }
}

/* ----------------------------------------------------------------------
   vector: 1 largest |dr| [m], 2 surface, 3 near-surface, 4 interior
   particles of the last evaluation
------------------------------------------------------------------------- */

double FixSPHShift::compute_vector(int n)
{
  return (n >= 0 && n < 4) ? last[n] : 0.0;
}

double FixSPHShift::memory_usage()
{
  return 11.0 * nmax * sizeof(double);
}

/* ----------------------------------------------------------------------
   restart: global {valid, last[4]}, per atom {4, dr}; after read_restart
   the values follow their atoms (Atom::GROW) until the first set-up
------------------------------------------------------------------------- */

void FixSPHShift::grow_work()
{
  if (atom->nmax <= nmax) return;
  nmax = atom->nmax;
  memory->destroy(dr);
  memory->destroy(lambda);
  memory->destroy(gradc);
  memory->destroy(nsum);
  memory->create(dr, nmax, 3, "sph/shift:dr");
  memory->create(nsum, nmax, 4, "sph/shift:nsum");
  memory->create(lambda, nmax, "sph/shift:lambda");
  memory->create(gradc, nmax, 3, "sph/shift:gradc");
}

void FixSPHShift::use_saved()
{
  grow_work();
  for (int i = 0; i < atom->nlocal; i++)
    for (int k = 0; k < 3; k++) dr[i][k] = saved.a[i][k];
  ready = 1;
  restore = 0;
  saved.destroy(memory);
}

void FixSPHShift::write_restart(FILE *fp)
{
  const double list[5] = {(valid && ready) ? 1.0 : 0.0, last[0], last[1], last[2], last[3]};
  restart_common::write_global(comm, fp, list, 5);
}

void FixSPHShift::restart(char *buf)
{
  const auto *list = (const double *) buf;
  if (static_cast<int>(list[0]) == 0) return;
  for (int k = 0; k < 4; k++) last[k] = list[1 + k];
  restore = 1;
  saved.grow(memory, atom->nmax);
}

int FixSPHShift::pack_restart(int i, double *buf)
{
  const int ok = valid && ready && i < nmax;
  for (int k = 0; k < 3; k++) buf[1 + k] = ok ? dr[i][k] : 0.0;
  buf[0] = 4;
  return 4;
}







