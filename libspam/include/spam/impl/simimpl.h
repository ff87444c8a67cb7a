/* Private: the SpamSim object, which holds the state of every module; each module declares its functions in a
   header of its own (parallelimpl.h, pairsimpl.h, termimpl.h, modelimpl.h, ioimpl.h, monitorimpl.h,
   sceneimpl.h), and tests/c/check_layering.py checks that no module calls one above it. */
#ifndef SPAM_SIMIMPL_H
#define SPAM_SIMIMPL_H

#include <spam.h>
#include <petsc/private/petscimpl.h>
#include <petscdmda.h>
#include <petscsf.h>
#include <stdio.h>
#include <spam/impl/kernelimpl.h>
#include <spam/impl/eosimpl.h>
#include <spam/impl/potentialimpl.h>
#include <spam/impl/stageimpl.h>
#include <spam/impl/termimpl.h>
#include <spam/impl/layoutimpl.h>
#include <spam/impl/parallelimpl.h>
#include <spam/impl/pairsimpl.h>
#include <spam/impl/modelimpl.h>
#include <spam/impl/ioimpl.h>
#include <spam/impl/monitorimpl.h>
#include <spam/impl/lyapunovimpl.h>
#include <spam/impl/sceneimpl.h>
#include "../../../src/interact/tensor.h"

struct _SpamSimOps {
  PetscErrorCode (*dummy)(SpamSim);
};

struct _p_SpamSim {
  PETSCHEADER(struct _SpamSimOps);
  PetscBool setupcalled, is_twin;

  SpamParticles particles; /* the swarm, its box and decomposition, the halo (parallel/) */

  /* physics, read-only after set-up; one evaluation's working state */
  SpamModel model;
  SpamStage stage;
  SpamScene scene; /* the builder of the initial state (scene/) */

  /* particles */
  SpamLayout layout; /* the state's layout, for the TS types */
  Vec        X;      /* borrowed from the swarm field "u" between rebuilds */
  TS         ts;

  SpamLists     lists; /* the Verlet lists and their skin (pairs/, the skin adapted by model/rebuild.c) */
  SpamObservers obs;   /* the observers' stage and fields (model/pipeline.c) */
  PetscBool     needs_rebuild, list_overrun;
  PetscReal    *uprev; /* state before the current step, to redo it after a stale-list rebuild */
  PetscInt      uprev_cap;
  PetscInt64    redos;

  /* observation */
  SpamMonitoring mon; /* the monitors, their settings and verdicts (monitor/) */
  char           run_name[SPAM_NAME_LEN];
  char           summary_file[PETSC_MAX_PATH_LEN], output_file[PETSC_MAX_PATH_LEN], output_xyz_file[PETSC_MAX_PATH_LEN];
  PetscInt       stop_signal, stop_step; /* a signal stopped the last advance after step stop_step (sim/signals.c) */
  PetscBool      stop_reported;          /* a summary said "stopped" */
  SpamFigure    *figures;
  PetscInt       nfigures, capfigures;
  char          *headline[16]; /* -spam_headline: the figures a scene leads with */
  PetscInt       nheadline;
  void          *output;                /* the writers of -spam_output and -spam_output_xyz (io/output.h) */
  PetscBool      failed;                /* a step failed: output is discarded */
  PetscBool      unstable_ckpt_written; /* the post-mortem checkpoint (FILE.unstable.h5) is written (sim/solve.c) */

  /* a second run in lockstep (chaos offset or the MD isomorph) */
  char         twin_type[SPAM_NAME_LEN];
  PetscReal    twin_offset, twin_tol;
  SpamSim      twin;
  PetscOptions own_options;

  /* Lyapunov exponents: tangent vectors in the state (lyapunov/) */
  SpamLyapunov lyap;

  /* an ensemble of independent starts (sim/ensemble.c): this simulation then holds no particles */
  PetscInt  ensemble;        /* -spam_ensemble K members (0: a single run) */
  PetscInt  ensemble_groups; /* -spam_ensemble_groups: rank groups running members at once */
  PetscBool ensemble_files;  /* -spam_ensemble_member_files: each member writes its own summary and output */
  PetscBool ensemble_member; /* this simulation is a member: it ignores -spam_ensemble */
  PetscReal ensemble_time;   /* the members' final time and step count, once they ran */
  PetscInt  ensemble_steps;

  /* SpamSimSetCheckUnused: options given directly (command line, keywords) that nothing may leave unread */
  PetscBool check_unused, check_unused_print;
  char    **strict;
  PetscInt  nstrict;

  /* checkpoint and restart (io/checkpoint.c) */
  char       checkpoint_file[PETSC_MAX_PATH_LEN], restart_file[PETSC_MAX_PATH_LEN]; /* -spam_checkpoint, -spam_restart */
  PetscInt   checkpoint_every;                                                      /* -spam_checkpoint_every N (0: never) */
  PetscInt   checkpoint_last_step;                                                  /* the step of the last one written or read, -1 before */
  PetscBool  ckpt_restore;                                                          /* a restart: the monitors take their records below instead of a first observation */
  PetscInt   ckpt_nblob;                                                            /* the monitors' records, by monitor name: gathered for a checkpoint, or read from one */
  char       ckpt_blob_name[16][64];
  PetscInt   ckpt_blob_n[16];
  PetscReal *ckpt_blob[16];
  PetscBool  keep_tangent; /* the state came from a checkpoint: the Lyapunov start keeps its tangent vectors */

  /* cost */
  PetscLogDouble wall_start, wall_seconds;
  PetscInt64     rhs_evals, pair_evals, rebuilds;
};

/* The behaviour class of a particle type (SPAM_TYPE_FLUID, _ATOM, _WALL; the built-in types are their own):
   what every per-particle test of a type asks. */
static inline PetscInt SpamTypeClass(SpamSim sim, PetscInt t)
{
  return sim->model.rules.cls[t];
}

/* Is a type of this class in the run (over all ranks, after SpamSimSetUp)? */
static inline PetscBool SpamTypeClassPresent(SpamSim sim, PetscInt cls)
{
  for (PetscInt t = 0; t < sim->model.rules.ntypes; t++)
    if (sim->model.type_present[t] && sim->model.rules.cls[t] == cls) return PETSC_TRUE;
  return PETSC_FALSE;
}

/* The MD potential of a pair of types. */
static inline SpamPotential SpamPairPotential(SpamSim sim, PetscInt a, PetscInt b)
{
  return sim->model.pair_potential[a][b];
}

/* sim/ */
PETSC_INTERN PetscErrorCode SpamSimAdvance(SpamSim, PetscInt, PetscReal);
PETSC_INTERN PetscErrorCode SpamOptionsCarry(MPI_Comm, PetscOptions);
PETSC_INTERN PetscErrorCode SpamSimSolveEnsemble(SpamSim);
PETSC_INTERN PetscErrorCode SpamSimMonitorsStart(SpamSim);
PETSC_INTERN PetscErrorCode SpamSimCheckpointWrite(SpamSim, const char[]);
PETSC_INTERN PetscErrorCode SpamSignalsCheck(SpamSim, PetscBool *);
PETSC_INTERN const char    *SpamSignalName(PetscInt);
/* monitor/stability.c: the particle and quantity of an unstable verdict (collective) */
PETSC_INTERN PetscErrorCode SpamStabilityLocate(SpamSim, const PetscReal[], PetscInt, PetscReal);
PETSC_INTERN PetscErrorCode SpamStabilityStop(SpamSim, PetscInt, PetscInt, const PetscReal[]);

#endif
