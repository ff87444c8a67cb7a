/* Equations of state on their own (no particles): the dense fluid of the seed's section 8 and the Tait liquid.
     - values at the dense fits' expansion point (their own constants, PV/N = 5 eps and kT = eps at n = 1 and
       E/N = 1.443 eps, not MD's 5.04 and 1.44), for m = 1 and, converted, for m = 2 with eps = 1.3;
     - every derivative against centred finite differences (relative 1e-7) over a grid of states;
     - a positive sound speed near the expansion point, and states outside the range (P <= 0, kT <= 0) refused;
     - the wall energy: -spam_eos_dense_wall_energy inverse reads back kT(rho, e(rho, T)) = T to 1e-12 for
       rho in [0.8, 1.2] and T in [0.5, 10]; expansion (the seed's third fit) reads back about 10.45 at T = 10,
       n = 1, pinned in [10.3, 10.6];
     - Tait: P(rho0) = P0, c^2(rho0) = c0^2, B = rho0 c0^2 / gamma, rho <= 0 refused.
   Prints the figures it checks. */
#include <spam/impl/eosimpl.h>

static const char help[] = "Equation-of-state unit test (dense, tait).\n";

/* Creates an EOS and reads the options currently in the database, as the simulation does. */
static PetscErrorCode CreateEOS(const char *type, PetscReal mass, const char *opts, SpamEOS *eos)
{
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsClear(NULL));
  if (opts) PetscCall(PetscOptionsInsertString(NULL, opts));
  PetscCall(SpamEOSCreate(type, "spam_eos_", mass, eos));
  PetscOptionsBegin(PETSC_COMM_WORLD, NULL, "EOS test", NULL);
  PetscCall(SpamEOSSetFromOptions(*eos, PetscOptionsObject));
  PetscOptionsEnd();
  PetscFunctionReturn(0);
}

static PetscErrorCode CheckClose(const char *what, PetscReal got, PetscReal want, PetscReal rtol)
{
  PetscFunctionBeginUser;
  PetscCheck(PetscAbsReal(got - want) <= rtol * PetscMax(PetscAbsReal(want), 1.0), PETSC_COMM_WORLD, PETSC_ERR_PLIB, "%s: got %.15g, expected %.15g (tolerance %g)", what, (double)got, (double)want, (double)rtol);
  PetscFunctionReturn(0);
}

/* Analytic derivatives against centred differences of P and kT at (rho, e); returns the worst relative error. */
static PetscErrorCode CheckDerivatives(SpamEOS eos, PetscReal rho, PetscReal e, PetscReal *worst)
{
  PetscReal an[4], fd[4], Pr, P1, T1, P2, T2, hr = 1e-5 * rho, he = 1e-5 * PetscMax(PetscAbsReal(e), 1.0);

  PetscFunctionBeginUser;
  eos->derivatives(eos, rho, e, &an[0], &an[1], &an[2], &an[3]);
  (void)eos->state(eos, rho + hr, e, &Pr, &P1, &T1);
  (void)eos->state(eos, rho - hr, e, &Pr, &P2, &T2);
  fd[0] = (P1 - P2) / (2 * hr);
  fd[2] = (T1 - T2) / (2 * hr);
  (void)eos->state(eos, rho, e + he, &Pr, &P1, &T1);
  (void)eos->state(eos, rho, e - he, &Pr, &P2, &T2);
  fd[1] = (P1 - P2) / (2 * he);
  fd[3] = (T1 - T2) / (2 * he);
  for (PetscInt k = 0; k < 4; k++) {
    const char *names[4] = {"dP/drho", "dP/de", "dkT/drho", "dkT/de"};
    PetscReal   err      = PetscAbsReal(an[k] - fd[k]) / PetscMax(PetscAbsReal(an[k]), 1.0);

    *worst = PetscMax(*worst, err);
    PetscCheck(err <= 1e-7, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "%s %s at rho %g, e %g: analytic %.12g, centred difference %.12g (relative %.2e > 1e-7)", eos->type, names[k], (double)rho, (double)e, (double)an[k], (double)fd[k], (double)err);
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode TestDense(void)
{
  const struct {
    PetscReal   m, eps;
    const char *opts;
  } cases[2]      = {{1.0, 1.0, NULL}, {2.0, 1.3, "-spam_eos_dense_eps 1.3"}};
  PetscReal worst = 0.0;

  PetscFunctionBeginUser;
  for (PetscInt c = 0; c < 2; c++) {
    SpamEOS         eos;
    const PetscReal m = cases[c].m, eps = cases[c].eps, rho0 = m * 1.0, e0 = 1.443 * eps / m;
    PetscReal       Prho2, P, T, dPdrho, dPde, dTdrho, dTde, c2;
    PetscBool       ok;

    PetscCall(CreateEOS("dense", m, cases[c].opts, &eos));
    PetscCheck(eos->energy_dependent, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "dense: the pressure depends on e");
    /* the expansion point: n = 1, E/N = 1.443 eps: PV/N = 5 eps, kT = eps */
    ok = eos->state(eos, rho0, e0, &Prho2, &P, &T);
    PetscCheck(ok, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "dense: the expansion point is refused");
    PetscCall(CheckClose("dense P at the expansion point", P, 5.0 * eps, 1e-14));
    PetscCall(CheckClose("dense kT at the expansion point", T, eps, 1e-14));
    PetscCall(CheckClose("dense P/rho^2 at the expansion point", Prho2, 5.0 * eps / (m * m), 1e-14));
    /* d(PV/N)/d drho = 8 and d/d de = 2.5 at the point, so dP/drho = eps (5 + 8) / m and dP/de = 2.5 rho */
    eos->derivatives(eos, rho0, e0, &dPdrho, &dPde, &dTdrho, &dTde);
    PetscCall(CheckClose("dense dP/drho at the expansion point", dPdrho, 13.0 * eps / m, 1e-14));
    PetscCall(CheckClose("dense dP/de at the expansion point", dPde, 2.5 * rho0, 1e-14));
    PetscCall(CheckClose("dense dkT/drho at the expansion point", dTdrho, -eps / m, 1e-14));
    PetscCall(CheckClose("dense dkT/de at the expansion point", dTde, 0.7 * m, 1e-14));
    c2 = SpamEOSSound2(eos, rho0, e0);
    PetscCall(CheckClose("dense c^2 at the expansion point", c2, eps / m * (13.0 + 5.0 * 2.5), 1e-14));
    if (c == 0) PetscCall(PetscPrintf(PETSC_COMM_WORLD, "dense at n = 1, E/N = 1.443: PV/N = %g, kT = %g, c^2 = %g (m = 1, eps = 1)\n", (double)P, (double)T, (double)c2));
    /* derivatives and a positive sound speed over a grid about the point */
    for (PetscInt i = 0; i <= 8; i++)
      for (PetscInt j = 0; j <= 8; j++) {
        PetscReal rho = rho0 * (0.8 + 0.05 * i), e = e0 + (-0.4 + 0.1 * j) * eps / m;

        PetscCall(CheckDerivatives(eos, rho, e, &worst));
        c2 = SpamEOSSound2(eos, rho, e);
        PetscCheck(c2 > 0.0 && eos->state(eos, rho, e, &Prho2, &P, &T), PETSC_COMM_WORLD, PETSC_ERR_PLIB, "dense: the state rho %g, e %g near the expansion point is refused (c^2 %g)", (double)rho, (double)e, (double)c2);
      }
    /* outside the range: de = -3 gives PV/N = -2.5 (and kT = -1.1); de = -1.5 keeps P > 0 (1.25) but kT = -0.05 */
    ok = eos->state(eos, rho0, e0 - 3.0 * eps / m, &Prho2, &P, &T);
    PetscCheck(!ok && P < 0.0, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "dense: P = %g <= 0 was not refused", (double)P);
    ok = eos->state(eos, rho0, e0 - 1.5 * eps / m, &Prho2, &P, &T);
    PetscCheck(!ok && P > 0.0 && T < 0.0, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "dense: kT = %g <= 0 (P = %g) was not refused", (double)T, (double)P);
    ok = eos->state(eos, 0.0, e0, &Prho2, &P, &T);
    PetscCheck(!ok, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "dense: rho = 0 was not refused");
    /* the default wall energy is the exact inverse */
    for (PetscInt i = 0; i <= 8; i++)
      for (PetscInt j = 0; j <= 19; j++) {
        PetscReal rho = m * (0.8 + 0.05 * i), Tw = eps * (0.5 + 0.5 * j), e;

        PetscCall(eos->energy(eos, rho, Tw, &e));
        (void)eos->state(eos, rho, e, &Prho2, &P, &T);
        PetscCheck(PetscAbsReal(T - Tw) <= 1e-12 * Tw, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "dense wall energy inverse: a wall at rho %g, T %g reads back kT = %.15g", (double)rho, (double)Tw, (double)T);
      }
    PetscCall(SpamEOSView(eos, PETSC_VIEWER_STDOUT_WORLD));
    PetscCall(SpamEOSDestroy(&eos));

    /* the seed's third fit: not the inverse; the documented readback at T = 10, n = 1 */
    {
      PetscReal e, worst_rel = 0.0;
      char      opts[128];

      PetscCall(PetscSNPrintf(opts, sizeof(opts), "-spam_eos_dense_wall_energy expansion -spam_eos_dense_eps %g", (double)eps));
      PetscCall(CreateEOS("dense", m, opts, &eos));
      PetscCall(eos->energy(eos, rho0, 10.0 * eps, &e));
      (void)eos->state(eos, rho0, e, &Prho2, &P, &T);
      PetscCall(PetscPrintf(PETSC_COMM_WORLD, "dense wall energy expansion (m = %g, eps = %g): a wall at n = 1, kT = 10 eps gets E/N = %.6g eps and reads back kT = %.6g eps\n", (double)m, (double)eps, (double)(m * e / eps), (double)(T / eps)));
      PetscCheck(T / eps >= 10.3 && T / eps <= 10.6, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "dense wall energy expansion: readback %g at T = 10 outside the documented [10.3, 10.6]", (double)(T / eps));
      PetscCall(CheckClose("dense expansion readback at T = 10 (1 + 0.7 * 13.5)", T / eps, 10.45, 1e-12));
      for (PetscInt i = 0; i <= 8; i++)
        for (PetscInt j = 0; j <= 19; j++) {
          PetscReal rho = m * (0.8 + 0.05 * i), Tw = eps * (0.5 + 0.5 * j);

          PetscCall(eos->energy(eos, rho, Tw, &e));
          (void)eos->state(eos, rho, e, &Prho2, &P, &T);
          worst_rel = PetscMax(worst_rel, PetscAbsReal(T - Tw) / Tw);
        }
      if (c == 0) PetscCall(PetscPrintf(PETSC_COMM_WORLD, "dense wall energy expansion: worst |kT - T|/T over rho in [0.8, 1.2], T in [0.5, 10]: %.4f\n", (double)worst_rel));
      PetscCall(SpamEOSDestroy(&eos));
    }
  }
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "dense: worst derivative error against centred differences %.2e\n", (double)worst));
  PetscFunctionReturn(0);
}

static PetscErrorCode TestTait(void)
{
  SpamEOS   eos;
  PetscReal Prho2, P, T, worst = 0.0, e;
  PetscBool ok;

  PetscFunctionBeginUser;
  /* defaults: rho0 1, c0 10, gamma 7, P0 0 */
  PetscCall(CreateEOS("tait", 1.0, NULL, &eos));
  PetscCheck(!eos->energy_dependent, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "tait: the pressure does not depend on e");
  ok = eos->state(eos, 1.0, 0.3, &Prho2, &P, &T);
  PetscCheck(ok && P == 0.0 && T == 0.3, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "tait: P(rho0) = %g, kT = %g", (double)P, (double)T);
  PetscCall(CheckClose("tait c^2 at rho0", SpamEOSSound2(eos, 1.0, 0.3), 100.0, 1e-14));
  (void)eos->state(eos, 2.0, 0.3, &Prho2, &P, &T);
  PetscCall(CheckClose("tait P(2 rho0) = B (2^7 - 1)", P, 100.0 / 7.0 * 127.0, 1e-14));
  PetscCall(SpamEOSDestroy(&eos));

  /* other parameters, another mass */
  PetscCall(CreateEOS("tait", 0.5, "-spam_eos_tait_rho0 2 -spam_eos_tait_c0 3 -spam_eos_tait_gamma 1.4 -spam_eos_tait_p0 0.25", &eos));
  ok = eos->state(eos, 2.0, 0.3, &Prho2, &P, &T);
  PetscCheck(ok, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "tait: rho0 refused");
  PetscCall(CheckClose("tait P(rho0) = P0", P, 0.25, 1e-14));
  PetscCall(CheckClose("tait kT = m e", T, 0.15, 1e-14));
  PetscCall(CheckClose("tait c^2 at rho0 = c0^2", SpamEOSSound2(eos, 2.0, 0.3), 9.0, 1e-14));
  (void)eos->state(eos, 3.0, 0.3, &Prho2, &P, &T);
  PetscCall(CheckClose("tait P(1.5 rho0)", P, 2.0 * 9.0 / 1.4 * (PetscPowReal(1.5, 1.4) - 1.0) + 0.25, 1e-14));
  for (PetscInt i = 0; i <= 20; i++) PetscCall(CheckDerivatives(eos, 2.0 * (0.5 + 0.05 * i), 0.3, &worst));
  PetscCall(eos->energy(eos, 2.0, 0.7, &e));
  (void)eos->state(eos, 2.0, e, &Prho2, &P, &T);
  PetscCall(CheckClose("tait wall readback", T, 0.7, 1e-14));
  PetscCheck(!eos->state(eos, 0.0, 0.3, &Prho2, &P, &T) && !eos->state(eos, -1.0, 0.3, &Prho2, &P, &T), PETSC_COMM_WORLD, PETSC_ERR_PLIB, "tait: rho <= 0 was not refused");
  PetscCall(SpamEOSView(eos, PETSC_VIEWER_STDOUT_WORLD));
  PetscCall(SpamEOSDestroy(&eos));
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "tait: worst derivative error against centred differences %.2e\n", (double)worst));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  PetscCall(PetscInitialize(&argc, &argv, NULL, help));
  PetscCall(TestDense());
  PetscCall(TestTait());
  PetscCall(PetscOptionsClear(NULL));
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "eos: all checks passed\n"));
  PetscCall(PetscFinalize());
  return 0;
}
