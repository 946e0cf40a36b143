/* ----------------------------------------------------------------------
   lmpsed plugin: fix flow/drive

     fix ID group flow/drive axis x|y|z target U [time T] [start a0]

   Adds f_i += m_i a e_axis to every atom of the group (m_i = per-atom mass
   if the atom style has one, else the per-type mass: as fix gravity) and
   sets a every time step with a PI controller on the group's bulk velocity
   U_b = sum m_i v_i,axis / sum m_i (all ranks), measured in post_force,
   i.e. from the half-step velocities v(n+1/2) of a velocity-Verlet step:

     e = U - U_b,   I += e dt / T^2,   a = 2 e / T + I,   I(0) = a0

   For the plant dU_b/dt = a (no drag) the closed loop has a double pole at
   -1/T (critical damping); with a linear drag k U_b it is overdamped. At a
   steady state U_b = U and a = I = the drag per unit mass of the flow.
   The set-up of a run applies the current a without updating the
   controller (a0 at the first set-up). a, I, U_b go into the restart file.
   Global scalar: a. Global vector (4): a, U_b, I, U (intensive).
------------------------------------------------------------------------- */

#include "fix_flow_drive.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "restart_common.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

static constexpr int RESTART_VALUES = 7;    // {tag, axis, a, I, U_b, U, T}
static constexpr double RESTART_TAG = 7301.0;

FixFlowDrive::FixFlowDrive(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), axis(-1), target(0.0), tau(0.0), accel(0.0), integral(0.0), ubulk(0.0),
    mass_total(0.0), restored(0)
{
  const char *usage = "fix ID group flow/drive axis x|y|z target U [time T] [start a0]";
  int have_target = 0, have_time = 0;
  double a0 = 0.0;
  for (int iarg = 3; iarg < narg; iarg++) {
    if (iarg + 1 >= narg) error->all(FLERR, "Illegal fix flow/drive command: {} needs a value ({})", arg[iarg], usage);
    if (strcmp(arg[iarg], "axis") == 0) {
      const char *s = arg[++iarg];
      if (strcmp(s, "x") == 0) axis = 0;
      else if (strcmp(s, "y") == 0) axis = 1;
      else if (strcmp(s, "z") == 0) axis = 2;
      else error->all(FLERR, "Fix flow/drive: axis must be x, y or z, not {}", s);
    } else if (strcmp(arg[iarg], "target") == 0) {
      target = utils::numeric(FLERR, arg[++iarg], false, lmp);
      have_target = 1;
    } else if (strcmp(arg[iarg], "time") == 0) {
      tau = utils::numeric(FLERR, arg[++iarg], false, lmp);
      if (tau <= 0.0) error->all(FLERR, "Fix flow/drive: time T must be > 0");
      have_time = 1;
    } else if (strcmp(arg[iarg], "start") == 0) {
      a0 = utils::numeric(FLERR, arg[++iarg], false, lmp);
    } else {
      error->all(FLERR, "Fix flow/drive: unknown keyword {} ({})", arg[iarg], usage);
    }
  }
  if (axis < 0 || !have_target) error->all(FLERR, "Illegal fix flow/drive command: {}", usage);
  if (axis == 2 && domain->dimension == 2) error->all(FLERR, "Fix flow/drive: axis z in a 2D simulation");
  if (!have_time) {
    // the default is a physical time, 0.1 s; only units with seconds as the time unit can have it
    if (strcmp(update->unit_style, "si") == 0 || strcmp(update->unit_style, "cgs") == 0)
      tau = 0.1;
    else
      error->all(FLERR, "Fix flow/drive: time T is required with units {} (the default 0.1 is in seconds)",
                 update->unit_style);
  }
  integral = a0;
  accel = a0;

  scalar_flag = 1;
  vector_flag = 1;
  size_vector = 4;
  global_freq = 1;
  extscalar = 0;
  extvector = 0;
  restart_global = 1;
  dynamic_group_allow = 1;
}

int FixFlowDrive::setmask()
{
  return POST_FORCE;
}

void FixFlowDrive::init()
{
  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "Fix flow/drive does not support run_style respa");
}

/* ----------------------------------------------------------------------
   U_b and the group's mass, summed over all ranks
------------------------------------------------------------------------- */

void FixFlowDrive::measure()
{
  double **v = atom->v;
  const int *mask = atom->mask;
  const int *type = atom->type;
  const double *rmass = atom->rmass;
  const double *mass = atom->mass;
  const int nlocal = atom->nlocal;
  double local[2] = {0.0, 0.0}, sum[2];
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double m = rmass ? rmass[i] : mass[type[i]];
    local[0] += m * v[i][axis];
    local[1] += m;
  }
  MPI_Allreduce(local, sum, 2, MPI_DOUBLE, MPI_SUM, world);
  if (sum[1] <= 0.0) error->all(FLERR, "Fix flow/drive {}: the group has no mass", id);
  mass_total = sum[1];
  ubulk = sum[0] / sum[1];
}

void FixFlowDrive::apply()
{
  double **f = atom->f;
  const int *mask = atom->mask;
  const int *type = atom->type;
  const double *rmass = atom->rmass;
  const double *mass = atom->mass;
  const int nlocal = atom->nlocal;
  const double acc = accel / force->ftm2v;    // f = m a in force units
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double m = rmass ? rmass[i] : mass[type[i]];
    f[i][axis] += m * acc;
  }
}

/* ----------------------------------------------------------------------
   set-up: the current a, no controller step (a run resumed from a restart
   file keeps the saved a, I and U_b, as the uninterrupted run has them)
------------------------------------------------------------------------- */

void FixFlowDrive::setup(int /*vflag*/)
{
  if (restored)
    restored = 0;
  else
    measure();    // diagnostic only
  apply();
}

void FixFlowDrive::post_force(int /*vflag*/)
{
  measure();
  const double e = target - ubulk;
  integral += e * update->dt / (tau * tau);
  accel = 2.0 * e / tau + integral;
  apply();
}

double FixFlowDrive::compute_scalar()
{
  return accel;
}

double FixFlowDrive::compute_vector(int n)
{
  switch (n) {
    case 0: return accel;
    case 1: return ubulk;
    case 2: return integral;
    default: return target;
  }
}

/* ----------------------------------------------------------------------
   restart file: global {tag, axis, a, I, U_b, U, T}
------------------------------------------------------------------------- */

void FixFlowDrive::write_restart(FILE *fp)
{
  const double list[RESTART_VALUES] = {RESTART_TAG, (double) axis, accel, integral, ubulk, target, tau};
  restart_common::write_global(comm, fp, list, RESTART_VALUES);
}

void FixFlowDrive::restart(char *buf)
{
  const auto *list = (const double *) buf;
  if (list[0] != RESTART_TAG) {
    if (comm->me == 0) error->warning(FLERR, "Fix flow/drive {}: unreadable restart data: starting afresh", id);
    return;
  }
  const int saved_axis = static_cast<int>(list[1]);
  if (saved_axis != axis) {
    if (comm->me == 0)
      error->warning(FLERR, "Fix flow/drive {}: the restart file drives axis {}, this fix axis {}: starting afresh",
                     id, "xyz"[saved_axis], "xyz"[axis]);
    return;
  }
  accel = list[2];
  integral = list[3];
  ubulk = list[4];
  restored = 1;
  if (comm->me == 0 && (list[5] != target || list[6] != tau))
    error->warning(FLERR, "Fix flow/drive {}: target or time differ from the restart file's ({} and {}): the "
                   "controller continues from the saved a and I", id, list[5], list[6]);
}
