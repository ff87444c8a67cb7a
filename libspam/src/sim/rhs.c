/* The TS right-hand side: refresh the records of owned and ghost particles, then the passes. */
#include <spam/impl/simimpl.h>

/* Owned records from a state array (stride nstate), positions moved into the box by their offsets. */
PetscErrorCode SpamSimLoadRecords(SpamSim sim, const PetscReal u[])
{
  PetscInt  dim = sim->dim, nvar = sim->nvar, bs = sim->nstate;
  PetscReal maxd2 = 0.0;

  PetscFunctionBegin;
  for (PetscInt p = 0; p < sim->nown; p++) {
    PetscReal       *r = &sim->rec[p * nvar], d2 = 0.0;
    const PetscReal *up = &u[p * bs];
    for (PetscInt d = 0; d < dim; d++) {
      PetscReal dd = up[d] - sim->nbr.xref[p * dim + d];
      r[d]         = up[d] + sim->offset[p * dim + d];
      d2 += dd * dd;
    }
    for (PetscInt k = dim; k < nvar; k++) r[k] = up[k];
    maxd2 = PetscMax(maxd2, d2);
  }
  /* a stage beyond half the skin makes the lists stale: the step is redone after a rebuild */
  if (maxd2 > 0.25 * sim->skin * sim->skin) sim->list_overrun = PETSC_TRUE;
  PetscFunctionReturn(0);
}

static PetscErrorCode Prepare(SpamSim sim, const PetscReal u[])
{
  PetscFunctionBegin;
  PetscCall(SpamSimLoadRecords(sim, u));
  PetscCall(SpamHaloRefreshRecords(sim));
  PetscCall(SpamPairTableFill(sim, sim->has_fluid));
  if (sim->has_fluid) PetscCall(SpamPassDensity(sim));
  if (sim->transport) PetscCall(SpamPassGradients(sim));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamSimRHSFunction(TS ts, PetscReal t, Vec X, Vec F, void *ctx)
{
  SpamSim          sim = (SpamSim)ctx;
  const PetscReal *u;
  PetscReal       *f;

  PetscFunctionBegin;
  (void)ts;
  (void)t;
  PetscCall(PetscLogEventBegin(SPAM_RHSEval, 0, 0, 0, 0));
  sim->rhs_evals++;
  PetscCall(VecGetArrayRead(X, &u));
  PetscCall(VecGetArray(F, &f));
  PetscCall(Prepare(sim, u));
  sim->pair_evals += sim->pairs.npairs;
  PetscCall(SpamPassRates(sim, f));
  for (PetscInt p = 0; p < sim->nown; p++) /* slots past the ledger (integrator history, tangent vectors) are their owners' */
    for (PetscInt k = sim->nvar + sim->nledger; k < sim->nstate; k++) f[p * sim->nstate + k] = 0.0;
  PetscCall(VecRestoreArray(F, &f));
  PetscCall(VecRestoreArrayRead(X, &u));
  PetscCall(PetscLogEventEnd(SPAM_RHSEval, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

/* Densities (and pressures, temperatures) at a state, for observers and output. */
PetscErrorCode SpamSimComputeDensity(SpamSim sim, const PetscReal u[])
{
  PetscFunctionBegin;
  PetscCall(SpamSimLoadRecords(sim, u));
  PetscCall(SpamHaloRefreshRecords(sim));
  PetscCall(SpamPairTableFill(sim, PETSC_TRUE));
  PetscCall(SpamPassDensity(sim));
  PetscFunctionReturn(0);
}

/* Global potential energy at a state. */
PetscErrorCode SpamSimComputePotentialEnergy(SpamSim sim, const PetscReal u[], PetscReal *epot)
{
  PetscReal loc = 0.0;

  PetscFunctionBegin;
  if (sim->has_atoms) {
    PetscCall(SpamSimLoadRecords(sim, u));
    PetscCall(SpamHaloRefreshRecords(sim));
    PetscCall(SpamPairTableFill(sim, PETSC_FALSE));
    PetscCall(SpamPassPotential(sim, &loc));
  }
  PetscCall(MPIU_Allreduce(&loc, epot, 1, MPIU_REAL, MPIU_SUM, PetscObjectComm((PetscObject)sim)));
  PetscFunctionReturn(0);
}
