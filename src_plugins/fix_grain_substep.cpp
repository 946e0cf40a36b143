/* ----------------------------------------------------------------------
   lmpsed plugin: fix grain/substep

   Integrates the grains of its group (x, v, omega, as fix nve/sphere)
   with their contact forces evaluated N times per time step: the water's
   step dt is set by the SPH limits (4.46), a Hertz contact needs
   dt <= t_c/20 (4.99), and with the contacts sub-stepped the water runs
   at its own step while the grains' contacts see dt/N.

   Impulse (r-RESPA) splitting of the force on a grain, F = F_slow + F_fast:
   F_slow is everything the regular step computes (water: MLJ or drag,
   gravity, any fix), F_fast the contacts: the pair sub-style (granular)
   and the listed fix wall/gran/region walls. With d = dt/N, per step:

     v += dt/2 F_slow/m                                 (initial_integrate)
     N times: v += d/2 F_fast/m; x += d v;
              F_fast(x) (all but the last); v += d/2 F_fast/m
     ... the regular step: neighbours, F_slow(x) ...
     F_fast(x)                                          (post_force)
     v += d/2 F_fast/m + dt/2 F_slow/m                  (final_integrate)

   and the same for omega with the torques. N = 1 is velocity Verlet,
   i.e. fix nve/sphere. The contact pair sub-style's compute() is switched
   off in the regular step (Pair::compute_flag) and the walls' post_force
   taken out of the step's list; this fix evaluates both itself, into
   scratch arrays (atom->f and atom->torque are swapped for them, so the
   water's forces are not touched), with the contact models' time step
   (tangential, rolling and twisting history) set to d. Ghost positions
   are refreshed between sub-steps by a forward communication.

   Restart: the contact force and torque of the last evaluation are
   written per atom, and used at the first set-up after read_restart
   instead of a new evaluation (which would see the full-step instead of
   the half-step velocities), so that a resumed run continues the
   uninterrupted one; fix restart/forces carries F_slow.
------------------------------------------------------------------------- */

#include "fix_grain_substep.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "pair.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

FixGrainSubstep::FixGrainSubstep(LAMMPS *lmp, int narg, char **arg) :
    FixCarriedState(lmp, narg, arg), contact_pair(nullptr), dtfull(0.0), dtsub(0.0), nmax_fast(0),
    nmax_work(0), ffast(nullptr), fwork(nullptr), twork(nullptr), fwall(nullptr), twall(nullptr), valid(0),
    grow_registered(0)
{
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "Fix grain/substep requires atom_style sphere (radius, rmass, omega, torque)");
  if (narg < 4)
    error->all(FLERR, "Illegal fix grain/substep command: fix ID group grain/substep N [pair STYLE] [disc] "
               "[walls ID ...]");
  nsub = utils::inumeric(FLERR, arg[3], false, lmp);
  if (nsub < 1 || nsub > 1000)
    error->all(FLERR, "Fix grain/substep: N = {} sub-steps; allowed 1 <= N <= 1000", nsub);
  pair_name = "granular";
  inertia = 0.4;
  int iarg = 4;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "pair") == 0) {
      if (iarg + 1 >= narg) error->all(FLERR, "Fix grain/substep: pair needs a pair style name");
      pair_name = arg[iarg + 1];
      pair_named = 1;
      iarg += 2;
    } else if (strcmp(arg[iarg], "disc") == 0) {
      if (domain->dimension != 2) error->all(FLERR, "Fix grain/substep disc requires a 2D simulation");
      inertia = 0.5;
      iarg += 1;
    } else if (strcmp(arg[iarg], "walls") == 0) {
      iarg += 1;
      while (iarg < narg && strcmp(arg[iarg], "pair") != 0 && strcmp(arg[iarg], "disc") != 0)
        wall_ids.emplace_back(arg[iarg++]);
    } else
      error->all(FLERR, "Fix grain/substep: unknown keyword {}", arg[iarg]);
  }
  // the walls' post_force is this fix's from now on (Modify builds its per-stage lists from fmask at init)
  for (const auto &wid : wall_ids) {
    int iw = modify->find_fix(wid);
    if (iw < 0) error->all(FLERR, "Fix grain/substep: no fix with ID {} (walls)", wid);
    if (!utils::strmatch(modify->fix[iw]->style, "^wall/gran"))
      error->all(FLERR, "Fix grain/substep: fix {} is {}, not a wall/gran style", wid, modify->fix[iw]->style);
    modify->fmask[iw] &= ~POST_FORCE;
  }
  // and the contact pair's compute() (here already: Verlet reads Pair::compute_flag before the fixes' init)
  if (force->pair) {
    Pair *p = force->pair_match(pair_name, 1, 0);
    if (p) p->compute_flag = 0;
  }
  time_integrate = 1;
  scalar_flag = 1;
  global_freq = 1;
  extscalar = 0;
  comm_reverse = 6;
  restart_global = 1;
  restart_peratom = 1;
  saved.width = 6;
  atom->add_callback(Atom::RESTART);
  atom->add_callback(Atom::GROW);
  grow_registered = 1;
}

FixGrainSubstep::~FixGrainSubstep()
{
  if (modify->get_fix_by_id(id)) {
    atom->delete_callback(id, Atom::RESTART);
    if (grow_registered) atom->delete_callback(id, Atom::GROW);
  }
  // give the contacts back to the regular step
  // (when LAMMPS itself is destroyed, force is gone before modify)
  Pair *p = (force && force->pair) ? force->pair_match(pair_name, 1, 0) : nullptr;
  if (p && update) {
    p->compute_flag = 1;
    p->reset_dt();
  }
  if (force)
    for (const auto &wid : wall_ids) {
      int iw = modify->find_fix(wid);
      if (iw >= 0) modify->fmask[iw] |= POST_FORCE;
    }
  memory->destroy(ffast);
  memory->destroy(fwork);
  memory->destroy(twork);
  memory->destroy(fwall);
  memory->destroy(twall);
  saved.destroy(memory);
}

int FixGrainSubstep::setmask()
{
  return INITIAL_INTEGRATE | POST_FORCE | FINAL_INTEGRATE;
}

/* ---------------------------------------------------------------------- */

void FixGrainSubstep::init()
{
  valid = 0;
  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "Fix grain/substep does its own multiple time stepping: use run_style verlet");
  // the contact pair (none where there is one grain: then the walls' contacts only)
  contact_pair = force->pair ? force->pair_match(pair_name, 1, 0) : nullptr;
  if (!contact_pair && pair_named)
    error->all(FLERR, "Fix grain/substep: pair style {} not found (as the pair style or one sub-style of "
               "hybrid/overlay)", pair_name);
  if (contact_pair) contact_pair->compute_flag = 0;
  walls.clear();
  for (const auto &wid : wall_ids) {
    int iw = modify->find_fix(wid);
    if (iw < 0) error->all(FLERR, "Fix grain/substep: wall fix {} was deleted", wid);
    modify->fmask[iw] &= ~POST_FORCE;
    walls.push_back(modify->fix[iw]);
  }
  dtfull = update->dt;
  set_contact_dt(dtfull / nsub);
}

/* ----------------------------------------------------------------------
   the contact models integrate their history (tangential displacement,
   rolling, twisting) with the time step they read at their init: d
------------------------------------------------------------------------- */

void FixGrainSubstep::set_contact_dt(double d)
{
  dtsub = d;
  const double dt = update->dt;
  update->dt = d;
  if (contact_pair) contact_pair->reset_dt();
  for (auto *w : walls) w->init();
  update->dt = dt;
}

void FixGrainSubstep::reset_dt()
{
  dtfull = update->dt;
  set_contact_dt(dtfull / nsub);
}

/* ---------------------------------------------------------------------- */

void FixGrainSubstep::grow_fast()
{
  if (atom->nmax > nmax_fast) {
    nmax_fast = atom->nmax;
    memory->grow(ffast, nmax_fast, 6, "grain/substep:ffast");
    memory->grow(fwall, nmax_fast, 3, "grain/substep:fwall");
    memory->grow(twall, nmax_fast, 3, "grain/substep:twall");
  }
  if (atom->nmax > nmax_work) {
    nmax_work = atom->nmax;
    memory->grow(fwork, nmax_work, 3, "grain/substep:fwork");
    memory->grow(twork, nmax_work, 3, "grain/substep:twork");
  }
}

/* ----------------------------------------------------------------------
   F_fast of the owned atoms at the current x, v, omega: the contact pair
   and the walls, accumulated into scratch arrays put in place of
   atom->f and atom->torque; with walls_apart (the set-up) the walls' part
   is also kept in fwall, twall
------------------------------------------------------------------------- */

void FixGrainSubstep::evaluate_contacts(bool walls_apart)
{
  grow_fast();
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  if (nall > 0) {
    memset(&fwork[0][0], 0, sizeof(double) * 3 * nall);
    memset(&twork[0][0], 0, sizeof(double) * 3 * nall);
  }
  double **f_keep = atom->f;
  double **t_keep = atom->torque;
  atom->f = fwork;
  atom->torque = twork;
  if (contact_pair) {
    contact_pair->compute(0, 0);
    if (force->newton_pair) comm->reverse_comm(this);
  }
  if (walls_apart)
    for (int i = 0; i < nlocal; i++)
      for (int k = 0; k < 3; k++) {
        fwall[i][k] = fwork[i][k];
        twall[i][k] = twork[i][k];
      }
  for (auto *w : walls) w->post_force(0);
  if (walls_apart)
    for (int i = 0; i < nlocal; i++)
      for (int k = 0; k < 3; k++) {
        fwall[i][k] = fwork[i][k] - fwall[i][k];
        twall[i][k] = twork[i][k] - twall[i][k];
      }
  atom->f = f_keep;
  atom->torque = t_keep;
  const int *mask = atom->mask;
  const bool flat = domain->dimension == 2;
  for (int i = 0; i < nlocal; i++) {
    if (mask[i] & groupbit) {
      for (int k = 0; k < 3; k++) {
        ffast[i][k] = fwork[i][k];
        ffast[i][3 + k] = twork[i][k];
      }
      if (flat) ffast[i][2] = ffast[i][3] = ffast[i][4] = 0.0;    // as fix enforce2d
    } else {
      for (int k = 0; k < 6; k++) ffast[i][k] = 0.0;
    }
  }
}

/* ---------------------------------------------------------------------- */

void FixGrainSubstep::setup(int /*vflag*/)
{
  if (grow_registered) {    // the first set-up: values from a restart file are used now or never
    atom->delete_callback(id, Atom::GROW);
    grow_registered = 0;
  }
  dtfull = update->dt;
  // did fix restart/forces put the last step's F_slow back in this set-up (it comes before this fix)?
  int forces_restored = 0;
  for (auto *fx : modify->get_fix_by_style("^restart/forces$")) {
    int dim = 0;
    auto *now = static_cast<int *>(fx->extract("restored_now", dim));
    if (now && *now) forces_restored = 1;
  }
  const int nlocal = atom->nlocal;
  const int *mask = atom->mask;
  double **f = atom->f;
  double **torque = atom->torque;
  if (restore && forces_restored)
    grow_fast();    // F_fast comes from the restart file: an evaluation would also apply the Coulomb limit to
                    // the contact history that fix restart/forces has just put back (set-up velocities)
  else
    evaluate_contacts(true);    // and the walls' part, which their own set-up added to atom->f
  if (restore) {
    for (int i = 0; i < nlocal; i++) {
      if (!(mask[i] & groupbit)) continue;
      for (int k = 0; k < 6; k++) ffast[i][k] = saved.a[i][k];
    }
    restore = 0;
    saved.destroy(memory);
    if (!forces_restored) {
      // the walls' set-up added their forces to atom->f: F_slow is without them
      for (int i = 0; i < nlocal; i++) {
        if (!(mask[i] & groupbit)) continue;
        for (int k = 0; k < 3; k++) {
          f[i][k] -= fwall[i][k];
          torque[i][k] -= twall[i][k];
        }
      }
    }
  } else {
    for (int i = 0; i < nlocal; i++) {
      if (!(mask[i] & groupbit)) continue;
      for (int k = 0; k < 3; k++) {
        if (forces_restored) {
          // saved before this fix took the contacts (or invalid): they are in F_slow, take them out
          f[i][k] -= ffast[i][k];
          torque[i][k] -= ffast[i][3 + k];
        } else {
          f[i][k] -= fwall[i][k];
          torque[i][k] -= twall[i][k];
        }
      }
    }
    if (forces_restored && comm->me == 0)
      error->warning(FLERR, "Fix grain/substep {}: no contact forces in the restart file; evaluated at the "
                     "set-up (the resumed run differs from the uninterrupted one by more than round-off)", id);
  }
  valid = 1;
}

/* ---------------------------------------------------------------------- */

void FixGrainSubstep::kick(double dt_slow, double dt_fast)
{
  double **v = atom->v;
  double **omega = atom->omega;
  double **f = atom->f;
  double **torque = atom->torque;
  const double *radius = atom->radius;
  const double *rmass = atom->rmass;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const double ftm2v = force->ftm2v;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double a = ftm2v / rmass[i];
    const double b = ftm2v / (inertia * radius[i] * radius[i] * rmass[i]);
    for (int k = 0; k < 3; k++) {
      v[i][k] += a * (dt_slow * f[i][k] + dt_fast * ffast[i][k]);
      omega[i][k] += b * (dt_slow * torque[i][k] + dt_fast * ffast[i][3 + k]);
    }
  }
}

void FixGrainSubstep::initial_integrate(int /*vflag*/)
{
  dtfull = update->dt;
  if (std::fabs(dtsub * nsub - dtfull) > 1e-12 * dtfull) set_contact_dt(dtfull / nsub);
  double **x = atom->x;
  double **v = atom->v;
  const int *mask = atom->mask;
  kick(0.5 * dtfull, 0.0);
  for (int s = 1; s <= nsub; s++) {
    kick(0.0, 0.5 * dtsub);
    const int nlocal = atom->nlocal;
    for (int i = 0; i < nlocal; i++) {
      if (!(mask[i] & groupbit)) continue;
      x[i][0] += dtsub * v[i][0];
      x[i][1] += dtsub * v[i][1];
      x[i][2] += dtsub * v[i][2];
    }
    if (s < nsub) {
      comm->forward_comm();
      evaluate_contacts();
      kick(0.0, 0.5 * dtsub);
    }
  }
  valid = 0;
}

void FixGrainSubstep::post_force(int /*vflag*/)
{
  evaluate_contacts();
}

void FixGrainSubstep::final_integrate()
{
  kick(0.5 * dtfull, 0.5 * dtsub);
  valid = 1;
}

double FixGrainSubstep::compute_scalar()
{
  return (double) nsub;
}

/* ---------------------------------------------------------------------- */

int FixGrainSubstep::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  const int last = first + n;
  for (int i = first; i < last; i++) {
    buf[m++] = fwork[i][0];
    buf[m++] = fwork[i][1];
    buf[m++] = fwork[i][2];
    buf[m++] = twork[i][0];
    buf[m++] = twork[i][1];
    buf[m++] = twork[i][2];
  }
  return m;
}

void FixGrainSubstep::unpack_reverse_comm(int n, int *list, double *buf)
{
  int m = 0;
  for (int i = 0; i < n; i++) {
    const int j = list[i];
    fwork[j][0] += buf[m++];
    fwork[j][1] += buf[m++];
    fwork[j][2] += buf[m++];
    twork[j][0] += buf[m++];
    twork[j][1] += buf[m++];
    twork[j][2] += buf[m++];
  }
}

/* ----------------------------------------------------------------------
   restart file: global {valid, 6}, per atom {7, F_fast, T_fast}
------------------------------------------------------------------------- */

void FixGrainSubstep::write_restart(FILE *fp)
{
  const double list[2] = {(double) valid, 6.0};
  restart_common::write_global(comm, fp, list, 2);
}

void FixGrainSubstep::restart(char *buf)
{
  const auto *list = (const double *) buf;
  if (static_cast<int>(list[0]) && static_cast<int>(list[1]) == 6) {
    restore = 1;
    saved.grow(memory, atom->nmax);
  } else if (comm->me == 0) {
    error->warning(FLERR, "Fix grain/substep {}: the restart file holds no valid contact forces (written "
                   "before the first run or after an init): they are re-evaluated", id);
  }
}

int FixGrainSubstep::pack_restart(int i, double *buf)
{
  int m = 1;
  for (int k = 0; k < 6; k++) buf[m++] = (valid && i < nmax_fast) ? ffast[i][k] : 0.0;
  buf[0] = m;
  return m;
}

double FixGrainSubstep::memory_usage()
{
  return (double) nmax_fast * 12 * sizeof(double) + (double) nmax_work * 6 * sizeof(double) +
      (double) saved.nmax * 6 * sizeof(double);
}
