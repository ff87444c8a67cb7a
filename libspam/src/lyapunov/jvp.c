/* The exact Jacobian-vector product J(u) delta (-spam_lyapunov_jvp exact, the default) for all K tangent vectors
   at once: the Lyapunov module's side of it, which checks that every part of the run has a linearisation, sizes
   the linearised stage and fills the owned tangent records from the state. The one sequencer (SpamPipelineJVP,
   model/pipeline.c) runs the linearised passes (pairs/linearised.c) in the RHS's order with their ghost
   refreshes, and the terms' per-particle linearisations. */
#include <petsc/private/petscimpl.h>
#include <spam/impl/parallelimpl.h>
#include <spam/impl/termimpl.h>
#include <spam/impl/modelimpl.h>
#include "../pairs/kinds.h"
#include <spam/impl/ioimpl.h>
#include <spam/impl/monitorimpl.h>
#include <spam/impl/lyapunovimpl.h>
#include <spam/impl/sceneimpl.h>
#include <spam/impl/utilimpl.h>

/* Refuses, by name, what has no linearisation: a term without ops.jvp, an EOS without its linear function, a
   kernel or potential without a second derivative. Collective (the same decision on every rank). */
PetscErrorCode SpamLyapunovJVPCheck(SpamSim sim)
{
  SpamModel  *model = SpamSimModel(sim);
  MPI_Comm    comm  = PetscObjectComm((PetscObject)sim);
  const char *fd    = "use -spam_lyapunov_jvp fd (a centred directional difference of the RHS)";
  PetscBool   kpot  = PETSC_FALSE;
  char        names[512];

  PetscFunctionBegin;
  for (PetscInt t = 0; t < model->nterms; t++) PetscCheck(model->terms[t]->ops.jvp, comm, PETSC_ERR_SUP, "-spam_lyapunov_jvp exact: the term %s provides no linearisation (ops.jvp): %s", model->terms[t]->name, fd);
  if (model->has_fluid) {
    if (!model->eos->linear) {
      PetscCall(SpamRegistryNamesFiltered(SpamEOSList, SpamEOSTypeIsLinear, "and", names, sizeof(names)));
      SETERRQ(comm, PETSC_ERR_SUP, "-spam_lyapunov_jvp exact: -spam_eos %s provides no linearisation (d(P/rho^2)/drho and d(P/rho^2)/de; the equations of state with one: %s): %s", model->eos_type, names, fd);
    }
    if (!SpamKernelHasSecond(model->kernel)) {
      PetscCall(SpamRegistryNamesFiltered(SpamKernelList, SpamKernelTypeHasSecond, "and", names, sizeof(names)));
      SETERRQ(comm, PETSC_ERR_SUP, "-spam_lyapunov_jvp exact: -spam_kernel %s provides no second derivative (the weight functions with one: %s): %s", model->kernel_type, names, fd);
    }
  }
  if (model->has_atoms) {
    for (PetscInt a = 0; a < model->rules.ntypes; a++)
      for (PetscInt b = a; b < model->rules.ntypes; b++) {
        SpamPotential pot = SpamModelPairPotential(model, a, b);
        if (!model->type_present[a] || !model->type_present[b] || !SpamPairKindHasPotential(model->rules.kind[SPAM_PASS_RATES][a][b])) continue;
        if (!pot || !pot->second) {
          PetscCall(SpamRegistryNamesFiltered(SpamPotentialList, SpamPotentialTypeHasSecond, "and", names, sizeof(names)));
          SETERRQ(comm, PETSC_ERR_SUP, "-spam_lyapunov_jvp exact: the potential %s of the pair %s:%s provides no second derivative (the pair potentials with one: %s): %s", pot ? pot->type : "(none)", model->rules.name[a], model->rules.name[b], names, fd);
        }
        PetscCall(PetscStrcmp(pot->type, "kernel", &kpot));
        if (kpot && !SpamKernelHasSecond(model->kernel)) {
          PetscCall(SpamRegistryNamesFiltered(SpamKernelList, SpamKernelTypeHasSecond, "and", names, sizeof(names)));
          SETERRQ(comm, PETSC_ERR_SUP, "-spam_lyapunov_jvp exact: -spam_potential kernel with -spam_kernel %s, which provides no second derivative (the weight functions with one: %s): %s", model->kernel_type, names, fd);
        }
      }
  }
  PetscFunctionReturn(0);
}

/* rate[(p K + k) nv + c] = (J(u) delta_k) of owned particle p, component c, for the state u whose RHS was just
   evaluated (its tables are current). Collective (ghost refreshes). */
PetscErrorCode SpamLyapunovJVPExact(SpamSim sim, const PetscReal u[], PetscReal rate[])
{
  SpamParticles  *particles = SpamSimParticles(sim);
  SpamModel      *model     = SpamSimModel(sim);
  SpamStage      *stage     = SpamSimStage(sim);
  SpamLyapunov    ly        = SpamSimLyapunov(sim);
  const PetscInt  K = ly->K, nv = particles->nvar, bs = particles->nstate, off = ly->off, dim = model->dim, n = particles->nown, ntot = n + particles->halo.nghost, *type = stage->ptype;
  SpamLinearStage lin;

  PetscFunctionBegin;
  if (ly->jcap < ntot) {
    PetscInt ng = model->transport ? dim * dim + dim : 0, nf = model->transport ? model->nflux : 0;
    PetscCall(PetscFree4(ly->tan, ly->dd, ly->dgrad, ly->dflux));
    ly->jcap = ntot + ntot / 4 + 1;
    PetscCall(PetscMalloc4(ly->jcap * K * nv, &ly->tan, ly->jcap * K * 3, &ly->dd, ly->jcap * K * ng, &ly->dgrad, ly->jcap * K * nf, &ly->dflux));
  }
  /* the owned tangent records (walls and atoms' e are outside phase space: zero); the sequencer does the rest */
  for (PetscInt p = 0; p < n; p++)
    for (PetscInt k = 0; k < K; k++)
      for (PetscInt c = 0; c < nv; c++) {
        PetscBool out                 = (PetscBool)(SpamModelTypeClass(model, type[p]) == SPAM_TYPE_WALL || (SpamModelTypeClass(model, type[p]) == SPAM_TYPE_ATOM && c == SPAM_E(dim)));
        ly->tan[(p * K + k) * nv + c] = out ? 0.0 : u[p * bs + off + k * nv + c];
      }
  lin.K     = K;
  lin.tan   = ly->tan;
  lin.dd    = ly->dd;
  lin.dgrad = ly->dgrad;
  lin.dflux = ly->dflux;
  PetscCall(SpamPipelineJVP(sim, &lin, rate));
  ly->jvp_evals += K; /* one linearised product per vector */
  PetscFunctionReturn(0);
}
