/* One row of the stability map: energies, moduli and phonons of a lattice, and the two verdicts. */
#include <spam/impl/analysisimpl.h>

/* The sweep's row: energies, moduli, phonons and the two verdicts. */
PetscErrorCode SpamLatticeStabilityCompute(const char kernel[], const char lattice[], PetscReal h, PetscReal strain, PetscInt nk, SpamLatticeStability *st)
{
  SpamLatticeSum s;
  PetscReal      bond, tolE;
  PetscBool      anyneg = PETSC_FALSE, allpos = PETSC_TRUE;

  PetscFunctionBegin;
  PetscCheck(strain != 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "The shear strain (-strain) must be nonzero");
  PetscCall(PetscMemzero(st, sizeof(*st)));
  PetscCall(SpamLatticeNeighbours(lattice, h, &st->neighbours));
  PetscCall(SpamLatticeGetBondAngle(lattice, &bond));
  PetscCall(SpamLatticePressure(kernel, lattice, h, &st->pressure));
  st->theta[0] = 0.0;
  st->theta[1] = 0.5 * bond;
  st->strain   = strain;
  for (PetscInt o = 0; o < 2; o++) {
    PetscCall(SpamLatticeShearEnergyRotated(kernel, lattice, h, strain, st->theta[o], &st->e0, &st->de[o]));
    PetscCall(SpamLatticeShearModulus(kernel, lattice, h, st->theta[o], &st->modulus[o]));
  }
  PetscCall(SpamLatticeSumCreate(kernel, lattice, h, h, &s));
  for (PetscInt p = 0; p < s.n; p++) {
    PetscReal r = PetscSqrtReal(s.R[2 * p] * s.R[2 * p] + s.R[2 * p + 1] * s.R[2 * p + 1]), w, dw, d2w;

    SpamLatticeSumKernel(&s, r, &w, &dw, &d2w);
    st->modulus_scale += 0.5 * (PetscAbsReal(d2w) * r * r + PetscAbsReal(dw) * r);
  }
  PetscCall(SpamLatticeSumDestroy(&s));
  /* a change below 1e-10 of the largest possible one counts as none */
  tolE = 1e-10 * 0.5 * strain * strain * st->modulus_scale;
  for (PetscInt o = 0; o < 2; o++) {
    if (st->de[o] < -tolE) anyneg = PETSC_TRUE;
    if (!(st->de[o] > tolE)) allpos = PETSC_FALSE;
  }
  st->shear = anyneg ? SPAM_STABILITY_UNSTABLE : allpos ? SPAM_STABILITY_STABLE : SPAM_STABILITY_NEUTRAL;
  st->nk    = nk;
  PetscCall(SpamLatticeDispersionScaled(kernel, lattice, h, nk, &st->omega2_min, st->kmin, &st->omega2_scale));
  if (st->omega2_scale == 0.0) st->dispersion = SPAM_STABILITY_NEUTRAL;
  else if (st->omega2_min < -1e-12 * st->omega2_scale) st->dispersion = SPAM_STABILITY_UNSTABLE;
  else if (st->omega2_min > 1e-12 * st->omega2_scale) st->dispersion = SPAM_STABILITY_STABLE;
  else st->dispersion = SPAM_STABILITY_NEUTRAL;
  PetscFunctionReturn(0);
}
