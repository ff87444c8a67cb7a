/* Lattice shear stability (seed section 6.1), pinned by cases checkable by hand:
   (a) h = 1.05 square lattice (4 neighbours at 1, none at sqrt 2) and h = 1.1 triangular lattice (6 at a):
       the library's energy change under simple shear equals the hand sum of w at the sheared bond lengths;
   (b) small strain: dE(1e-3)/dE(1e-4) = 100 and 2 dE / gamma^2 -> G, the modulus from w' and w'', which for
       those cases is G(0) = w'(1), G(45) = (w''(1) + w'(1))/2 (square) and G = (3/8) a^2 w'' + (9/8) a w'
       (triangular), with Lucy's w'' written out here; and the shapes' w'' match a difference of w';
   (c) phonons at small k = kappa n: the transverse polarization t is an eigenvector and omega^2 / kappa^2 = G,
       so the sign of the transverse branch near k = 0 is the sign of the shear modulus;
   (d) the triangular lattice is isotropic, G(0) = G(30 deg) = G(any), and the square lattice's
       G(theta) = G(0) cos^2 2theta + G(45) sin^2 2theta: both fail if the lattice sum misses vectors;
   (e) D(k) vanishes at reciprocal lattice vectors and is periodic with them.
   Tolerances are stated beside each check; nothing here needs reference data. */
#include <spam/impl/analysisimpl.h>

static const char help[] = "Lattice shear stability test.\n";

static const char *kernels[3] = {"lucy", "cusp", "monaghan"};

static PetscReal W(SpamKernel k, PetscReal r)
{
  PetscReal w, dw;

  SpamKernelEvaluate(k, r, &w, &dw);
  return w;
}

static PetscReal DW(SpamKernel k, PetscReal r)
{
  PetscReal w, dw;

  SpamKernelEvaluate(k, r, &w, &dw);
  return dw;
}

/* Lucy's w'' for range h in 2D, by hand: w = (5/pi)/h^2 (1 + 3q)(1 - q)^3, w'' = (5/pi)/h^4 12 (1 - q)(3q - 1). */
static PetscReal LucyD2W(PetscReal h, PetscReal r)
{
  PetscReal q = r / h;

  return q >= 1.0 ? 0.0 : 5.0 / PETSC_PI / PetscPowRealInt(h, 4) * 12.0 * (1.0 - q) * (3.0 * q - 1.0);
}

static PetscErrorCode CheckClose(const char what[], PetscReal got, PetscReal want, PetscReal tol, PetscReal *worst)
{
  PetscFunctionBeginUser;
  *worst = PetscMax(*worst, PetscAbsReal(got - want) / tol);
  PetscCheck(PetscAbsReal(got - want) <= tol, PETSC_COMM_SELF, PETSC_ERR_PLIB, "%s: got %.16e, want %.16e (difference %.3e > tolerance %.3e)", what, (double)got, (double)want, (double)PetscAbsReal(got - want), (double)tol);
  PetscFunctionReturn(0);
}

/* (a) and (b): the nearest-neighbour-only cases by hand. */
static PetscErrorCode TestHand(PetscReal *worst)
{
  PetscReal a = PetscSqrtReal(2.0 / PetscSqrtReal(3.0));

  PetscFunctionBeginUser;
  for (PetscInt t = 0; t < 3; t++) {
    SpamKernel k;
    PetscReal  h = 1.05, g = 0.01, e0, de, want;
    PetscInt   n;
    char       what[128];

    /* square: bonds (+-1, 0), (0, +-1) */
    PetscCall(SpamKernelCreate(kernels[t], 2, h, &k));
    PetscCall(SpamLatticeNeighbours("square", h, &n));
    PetscCheck(n == 4, PETSC_COMM_SELF, PETSC_ERR_PLIB, "square lattice at h = 1.05 has %" PetscInt_FMT " neighbours, not 4", n);
    PetscCall(SpamLatticeShearEnergy(kernels[t], "square", h, g, &e0, &de));
    PetscCall(PetscSNPrintf(what, sizeof(what), "(a) %s square h = 1.05 E0", kernels[t]));
    PetscCall(CheckClose(what, e0, 2.0 * W(k, 1.0), 1e-14 * W(k, 1.0), worst));
    /* x' = x + g y: (0, 1) -> (g, 1) */
    want = W(k, PetscSqrtReal(1.0 + g * g)) - W(k, 1.0);
    PetscCall(PetscSNPrintf(what, sizeof(what), "(a) %s square h = 1.05 dE, shear along x", kernels[t]));
    PetscCall(CheckClose(what, de, want, 1e-12 * PetscAbsReal(want), worst));
    /* slip at 45 degrees: (1, 0) -> (1 - g/2, -g/2), (0, 1) -> (g/2, 1 + g/2) */
    PetscCall(SpamLatticeShearEnergyRotated(kernels[t], "square", h, g, 0.25 * PETSC_PI, &e0, &de));
    want = W(k, PetscSqrtReal(1.0 - g + 0.5 * g * g)) + W(k, PetscSqrtReal(1.0 + g + 0.5 * g * g)) - 2.0 * W(k, 1.0);
    PetscCall(PetscSNPrintf(what, sizeof(what), "(a) %s square h = 1.05 dE, shear at 45 degrees", kernels[t]));
    PetscCall(CheckClose(what, de, want, 1e-12 * PetscAbsReal(want), worst));
    PetscCall(SpamKernelDestroy(&k));

    /* triangular: 6 bonds of length a at phi = 0, 60, ..., 300 degrees; x' = x + g y */
    h = 1.1;
    PetscCall(SpamKernelCreate(kernels[t], 2, h, &k));
    PetscCall(SpamLatticeNeighbours("triangular", h, &n));
    PetscCheck(n == 6, PETSC_COMM_SELF, PETSC_ERR_PLIB, "triangular lattice at h = 1.1 has %" PetscInt_FMT " neighbours, not 6", n);
    PetscCall(SpamLatticeShearEnergy(kernels[t], "triangular", h, g, &e0, &de));
    want = 0.0;
    for (PetscInt b = 0; b < 6; b++) {
      PetscReal phi = b * PETSC_PI / 3.0, x = a * PetscCosReal(phi), y = a * PetscSinReal(phi);

      want += 0.5 * (W(k, PetscSqrtReal((x + g * y) * (x + g * y) + y * y)) - W(k, a));
    }
    PetscCall(PetscSNPrintf(what, sizeof(what), "(a) %s triangular h = 1.1 dE", kernels[t]));
    PetscCall(CheckClose(what, de, want, 1e-12 * PetscAbsReal(want), worst));
    PetscCall(SpamKernelDestroy(&k));
  }

  /* (b) Lucy by hand */
  {
    SpamKernel k;
    PetscReal  h = 1.05, G0, G45, Gt, e0, de3, de4;

    PetscCall(SpamKernelCreate("lucy", 2, h, &k));
    PetscCall(SpamLatticeShearModulus("lucy", "square", h, 0.0, &G0));
    PetscCall(SpamLatticeShearModulus("lucy", "square", h, 0.25 * PETSC_PI, &G45));
    PetscCall(CheckClose("(b) lucy square h = 1.05 G(0) = w'(1)", G0, DW(k, 1.0), 1e-12 * PetscAbsReal(G0), worst));
    PetscCall(CheckClose("(b) lucy square h = 1.05 G(45) = (w''(1) + w'(1))/2", G45, 0.5 * (LucyD2W(h, 1.0) + DW(k, 1.0)), 1e-12 * PetscAbsReal(G45), worst));
    PetscCheck(G0 < 0.0 && G45 > 0.0, PETSC_COMM_SELF, PETSC_ERR_PLIB, "nearest-neighbour square lattice: expected G(0) < 0 < G(45), got %g, %g", (double)G0, (double)G45);
    PetscCall(SpamKernelDestroy(&k));
    h = 1.1;
    PetscCall(SpamKernelCreate("lucy", 2, h, &k));
    PetscCall(SpamLatticeShearModulus("lucy", "triangular", h, 0.0, &Gt));
    PetscCall(CheckClose("(b) lucy triangular h = 1.1 G = (3/8) a^2 w'' + (9/8) a w'", Gt, 0.375 * a * a * LucyD2W(h, a) + 1.125 * a * DW(k, a), 1e-12 * PetscAbsReal(Gt), worst));
    PetscCall(SpamKernelDestroy(&k));
    /* the small-strain limit: dE = G g^2/2 + K g^4, so dE(1e-3)/dE(1e-4) = 100 (1 + 2K/G 1e-6); here 2K/G ~ 10
       (w changes fast this near its edge, 0.05 from the bonds), and the rounding is ~1e-16 w / (G g^2) */
    PetscCall(SpamLatticeShearEnergy("lucy", "square", 1.05, 1e-3, &e0, &de3));
    PetscCall(SpamLatticeShearEnergy("lucy", "square", 1.05, 1e-4, &e0, &de4));
    PetscCall(CheckClose("(b) lucy square h = 1.05 dE(1e-3)/dE(1e-4)", de3 / de4, 100.0, 1e-2, worst));
    PetscCall(CheckClose("(b) lucy square h = 1.05 2 dE/g^2 at g = 1e-4", 2.0 * de4 / 1e-8, G0, 1e-6 * PetscAbsReal(G0), worst));
  }
  PetscFunctionReturn(0);
}

/* (b) continued: many neighbours, both orientations, every kernel; and the shapes' w'' against a difference of w'. */
static PetscErrorCode TestSmallStrain(PetscReal *worst)
{
  const char *lattices[2] = {"square", "triangular"};
  PetscReal   hs[3]       = {1.5, 2.2, 2.9};

  PetscFunctionBeginUser;
  for (PetscInt t = 0; t < 3; t++)
    for (PetscInt l = 0; l < 2; l++)
      for (PetscInt ih = 0; ih < 3; ih++) {
        SpamLatticeStability st;
        char                 what[128];

        PetscCall(SpamLatticeStabilityCompute(kernels[t], lattices[l], hs[ih], 1e-4, 8, &st));
        for (PetscInt o = 0; o < 2; o++) {
          PetscCall(PetscSNPrintf(what, sizeof(what), "(b) %s %s h = %g theta = %g: 2 dE/g^2 at g = 1e-4 vs G", kernels[t], lattices[l], (double)hs[ih], (double)st.theta[o]));
          PetscCall(CheckClose(what, 2.0 * st.de[o] / 1e-8, st.modulus[o], 1e-6 * st.modulus_scale, worst));
        }
      }
  for (PetscInt t = 0; t < 3; t++) {
    SpamLatticeSum s, fd;
    PetscReal      h = 2.0, c4 = 0.0;

    PetscCall(SpamLatticeSumCreate(kernels[t], "square", h, h, &s));
    PetscCall(SpamLatticeSumCreate(kernels[t], "square", h, h, &fd));
    fd.d2shape = NULL; /* the fallback every other kernel would use */
    c4         = s.k->dwscale * s.k->invh;
    for (PetscInt i = 1; i < 100; i++) {
      PetscReal r = (i + 0.37) * h / 100.0, w, dw, d2, d2fd;
      char      what[128];

      if (PetscAbsReal(r / h - 0.5) < 1e-3) continue; /* Monaghan's join: the stencil would straddle it */
      SpamLatticeSumKernel(&s, r, &w, &dw, &d2);
      SpamLatticeSumKernel(&fd, r, &w, &dw, &d2fd);
      PetscCall(PetscSNPrintf(what, sizeof(what), "(b) %s w''(%g) shape vs difference of w'", kernels[t], (double)r));
      PetscCall(CheckClose(what, d2, d2fd, 1e-9 * c4, worst));
    }
    PetscCall(SpamLatticeSumDestroy(&s));
    PetscCall(SpamLatticeSumDestroy(&fd));
  }
  PetscFunctionReturn(0);
}

/* (c): the transverse branch at small k along the two symmetric orientations. */
static PetscErrorCode TestLongWaves(PetscReal *worst)
{
  struct {
    const char *kernel, *lattice;
    PetscReal   h;
  } cases[] = {
    {"lucy", "square", 1.05}, {"lucy", "square", 1.5}, {"cusp", "square", 2.5}, {"monaghan", "square", 2.0}, {"lucy", "triangular", 1.5}, {"cusp", "triangular", 2.2}, {"monaghan", "triangular", 2.9},
  };
  PetscInt negative = 0, positive = 0;

  PetscFunctionBeginUser;
  for (size_t c = 0; c < sizeof(cases) / sizeof(cases[0]); c++) {
    SpamLatticeStability st;

    PetscCall(SpamLatticeStabilityCompute(cases[c].kernel, cases[c].lattice, cases[c].h, 0.01, 32, &st));
    for (PetscInt o = 0; o < 2; o++) {
      PetscReal th = st.theta[o], t[2] = {PetscCosReal(th), PetscSinReal(th)}, n[2] = {-t[1], t[0]}, kappa = 1e-4, k[2] = {kappa * n[0], kappa * n[1]}, D[4];
      PetscReal Dt[2], tDt, nDt;
      char      what[160];

      PetscCall(SpamLatticeDynamicalMatrix(cases[c].kernel, cases[c].lattice, cases[c].h, k, D));
      Dt[0] = D[0] * t[0] + D[1] * t[1];
      Dt[1] = D[2] * t[0] + D[3] * t[1];
      tDt   = t[0] * Dt[0] + t[1] * Dt[1];
      nDt   = n[0] * Dt[0] + n[1] * Dt[1];
      /* omega^2 = G kappa^2 (1 + O(kappa^2 h^2)): 1e-6 of the modulus scale */
      PetscCall(PetscSNPrintf(what, sizeof(what), "(c) %s %s h = %g theta = %g: omega_T^2/kappa^2 vs G", cases[c].kernel, cases[c].lattice, (double)cases[c].h, (double)th));
      PetscCall(CheckClose(what, tDt / (kappa * kappa), st.modulus[o], 1e-6 * st.modulus_scale, worst));
      PetscCall(PetscSNPrintf(what, sizeof(what), "(c) %s %s h = %g theta = %g: t is an eigenvector", cases[c].kernel, cases[c].lattice, (double)cases[c].h, (double)th));
      PetscCall(CheckClose(what, nDt / (kappa * kappa), 0.0, 1e-10 * st.modulus_scale, worst));
      PetscCheck((tDt < 0.0) == (st.modulus[o] < 0.0) && (st.modulus[o] < 0.0) == (st.de[o] < 0.0), PETSC_COMM_SELF, PETSC_ERR_PLIB, "(c) %s: signs of omega_T^2, G and dE disagree", what);
      if (st.modulus[o] < 0.0) negative++;
      else positive++;
    }
    /* a negative shear modulus shows on the zone grid too: its smallest k is (b/32), still a long wave */
    if (st.shear == SPAM_STABILITY_UNSTABLE)
      PetscCheck(st.dispersion == SPAM_STABILITY_UNSTABLE, PETSC_COMM_SELF, PETSC_ERR_PLIB, "(c) %s %s h = %g: shear unstable but no omega^2 < 0 on the grid", cases[c].kernel, cases[c].lattice, (double)cases[c].h);
  }
  PetscCheck(negative > 0 && positive > 0, PETSC_COMM_SELF, PETSC_ERR_PLIB, "(c) the cases should include both signs of G: %" PetscInt_FMT " negative, %" PetscInt_FMT " positive", negative, positive);
  PetscFunctionReturn(0);
}

/* (d): isotropy of the triangular lattice, the cos^2 2theta law of the square one. */
static PetscErrorCode TestIsotropy(PetscReal *worst)
{
  PetscReal hs[4] = {1.1, 1.5, 2.2, 2.9};

  PetscFunctionBeginUser;
  for (PetscInt t = 0; t < 3; t++)
    for (PetscInt ih = 0; ih < 4; ih++) {
      SpamLatticeStability st;
      PetscReal            G0, G30, G, G45, c, s, e0, de0, de30;
      char                 what[128];

      PetscCall(SpamLatticeStabilityCompute(kernels[t], "triangular", hs[ih], 0.01, 4, &st));
      PetscCall(SpamLatticeShearModulus(kernels[t], "triangular", hs[ih], 0.0, &G0));
      PetscCall(SpamLatticeShearModulus(kernels[t], "triangular", hs[ih], PETSC_PI / 6.0, &G30));
      PetscCall(SpamLatticeShearModulus(kernels[t], "triangular", hs[ih], 0.37, &G));
      PetscCall(PetscSNPrintf(what, sizeof(what), "(d) %s triangular h = %g: G(30) = G(0)", kernels[t], (double)hs[ih]));
      PetscCall(CheckClose(what, G30, G0, 1e-10 * st.modulus_scale, worst));
      PetscCall(PetscSNPrintf(what, sizeof(what), "(d) %s triangular h = %g: G(0.37) = G(0)", kernels[t], (double)hs[ih]));
      PetscCall(CheckClose(what, G, G0, 1e-10 * st.modulus_scale, worst));
      /* finite strain: E is even in g along both mirror lines, so the two differ at O(g^4) only */
      PetscCall(SpamLatticeShearEnergyRotated(kernels[t], "triangular", hs[ih], 1e-3, 0.0, &e0, &de0));
      PetscCall(SpamLatticeShearEnergyRotated(kernels[t], "triangular", hs[ih], 1e-3, PETSC_PI / 6.0, &e0, &de30));
      PetscCall(PetscSNPrintf(what, sizeof(what), "(d) %s triangular h = %g: dE(30) = dE(0) at g = 1e-3", kernels[t], (double)hs[ih]));
      PetscCall(CheckClose(what, 2.0 * de30 / 1e-6, 2.0 * de0 / 1e-6, 1e-5 * st.modulus_scale, worst));

      PetscCall(SpamLatticeStabilityCompute(kernels[t], "square", hs[ih], 0.01, 4, &st));
      PetscCall(SpamLatticeShearModulus(kernels[t], "square", hs[ih], 0.0, &G0));
      PetscCall(SpamLatticeShearModulus(kernels[t], "square", hs[ih], 0.25 * PETSC_PI, &G45));
      PetscCall(SpamLatticeShearModulus(kernels[t], "square", hs[ih], 0.37, &G));
      c = PetscCosReal(2 * 0.37), s = PetscSinReal(2 * 0.37);
      PetscCall(PetscSNPrintf(what, sizeof(what), "(d) %s square h = %g: G(0.37) = G(0) cos^2 + G(45) sin^2", kernels[t], (double)hs[ih]));
      PetscCall(CheckClose(what, G, G0 * c * c + G45 * s * s, 1e-10 * st.modulus_scale, worst));
    }
  PetscFunctionReturn(0);
}

/* (e): D vanishes at reciprocal lattice vectors and has their period. */
static PetscErrorCode TestPeriodicity(PetscReal *worst)
{
  const char *lattices[2] = {"square", "triangular"};
  PetscInt    m[4][2]     = {{1, 0}, {0, 1}, {1, 1}, {2, -3}};

  PetscFunctionBeginUser;
  for (PetscInt t = 0; t < 3; t++)
    for (PetscInt l = 0; l < 2; l++) {
      SpamLatticeStability st;
      PetscReal            a[4], b[4], h = 2.7, k0[2] = {0.31, -0.77}, D0[4];

      PetscCall(SpamLatticeGetBasis(lattices[l], a, b));
      for (PetscInt i = 0; i < 2; i++)
        for (PetscInt j = 0; j < 2; j++) {
          PetscReal dot = a[2 * i] * b[2 * j] + a[2 * i + 1] * b[2 * j + 1];
          PetscCall(CheckClose("(e) a_i . b_j = 2 pi delta_ij", dot, i == j ? 2.0 * PETSC_PI : 0.0, 1e-14, worst));
        }
      PetscCall(SpamLatticeStabilityCompute(kernels[t], lattices[l], h, 0.01, 4, &st));
      PetscCall(SpamLatticeDynamicalMatrix(kernels[t], lattices[l], h, k0, D0));
      for (PetscInt g = 0; g < 4; g++) {
        PetscReal G[2] = {m[g][0] * b[0] + m[g][1] * b[2], m[g][0] * b[1] + m[g][1] * b[3]}, kG[2] = {k0[0] + G[0], k0[1] + G[1]}, D[4];
        char      what[128];

        PetscCall(SpamLatticeDynamicalMatrix(kernels[t], lattices[l], h, G, D));
        for (PetscInt c = 0; c < 4; c++) {
          PetscCall(PetscSNPrintf(what, sizeof(what), "(e) %s %s: D(%d b1 + %d b2)[%d] = 0", kernels[t], lattices[l], (int)m[g][0], (int)m[g][1], (int)c));
          PetscCall(CheckClose(what, D[c], 0.0, 1e-12 * st.omega2_scale, worst));
        }
        PetscCall(SpamLatticeDynamicalMatrix(kernels[t], lattices[l], h, kG, D));
        for (PetscInt c = 0; c < 4; c++) {
          PetscCall(PetscSNPrintf(what, sizeof(what), "(e) %s %s: D(k + G)[%d] = D(k)", kernels[t], lattices[l], (int)c));
          PetscCall(CheckClose(what, D[c], D0[c], 1e-12 * st.omega2_scale, worst));
        }
      }
    }
  PetscFunctionReturn(0);
}

/* Bad input names the argument. */
static PetscErrorCode TestErrors(void)
{
  PetscErrorCode ierr;
  PetscReal      e0, de;
  PetscInt       n;

  PetscFunctionBeginUser;
  PetscCall(PetscPushErrorHandler(PetscReturnErrorHandler, NULL));
  ierr = SpamLatticeShearEnergy("lucy", "hexagonal", 1.5, 0.01, &e0, &de);
  PetscCheck(ierr == PETSC_ERR_ARG_UNKNOWN_TYPE, PETSC_COMM_SELF, PETSC_ERR_PLIB, "an unknown lattice should fail with PETSC_ERR_ARG_UNKNOWN_TYPE, got %d", (int)ierr);
  ierr = SpamLatticeShearEnergy("foo", "square", 1.5, 0.01, &e0, &de);
  PetscCheck(ierr == PETSC_ERR_ARG_UNKNOWN_TYPE, PETSC_COMM_SELF, PETSC_ERR_PLIB, "an unknown kernel should fail with PETSC_ERR_ARG_UNKNOWN_TYPE, got %d", (int)ierr);
  ierr = SpamLatticeNeighbours("square", -1.0, &n);
  PetscCheck(ierr == PETSC_ERR_ARG_OUTOFRANGE, PETSC_COMM_SELF, PETSC_ERR_PLIB, "a negative range should fail with PETSC_ERR_ARG_OUTOFRANGE, got %d", (int)ierr);
  PetscCall(PetscPopErrorHandler());
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  PetscReal worst = 0.0;

  PetscCall(PetscInitialize(&argc, &argv, NULL, help));
  PetscCall(TestHand(&worst));
  PetscCall(TestSmallStrain(&worst));
  PetscCall(TestLongWaves(&worst));
  PetscCall(TestIsotropy(&worst));
  PetscCall(TestPeriodicity(&worst));
  PetscCall(TestErrors());
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "lattice_stability: all checks passed, worst error %.3f of its tolerance\n", (double)worst));
  PetscCall(PetscFinalize());
  return 0;
}
