/* The speed of a small-amplitude sound wave in a smoothed-particle liquid against sqrt(dP/drho):
     test_sound_wave -options_file share/scenes/tait_wave.opts [-periods 2.5] [-tol 0.02]
   runs the scene (a 1D periodic lattice of smoothed particles, velocity v_x = A sin(k x) at rest density) and
   records the standing wave's amplitude a(t) = (2/N) sum_i v_i sin(k x_i) every step. a(t) = A cos(omega t):
   its zero crossings (linearly interpolated) are half a period apart, so omega = pi (number of intervals) /
   (time from the first to the last crossing), and the measured speed omega / k is compared with the EOS's
   sqrt(dP/drho) at the run's mean SPH density. The SPH density should equal the scene's rho0 (the scene file
   chooses the mass for that): checked to 1e-9.
   SPH's own linear dispersion is known in closed form: with summation density and P(rho0) = 0, a lattice of
   spacing a gives omega = c m S(k) / rho0, S(k) = -2 sum_{j >= 1} w'(j a) sin(k j a), so the speed is
   c m S(k) / (k rho0): below c by the lattice sum of r w'(r) (-0.40% for Lucy h = 2.5 a) and by k h (-0.08% at
   K = 1, N = 128). The measured speed must match that prediction to -disp_tol (1e-4), which checks the
   integration of the motion equations beyond the 2% of the continuum comparison. Uses the public API, and
   the weight function (spam/impl/kernelimpl.h) only for the prediction. */
#include <spam.h>
#include <spam/impl/kernelimpl.h>

static const char help[] = "Sound speed of a smoothed-particle liquid from a standing wave.\n";

/* (2/N) sum_i v_i sin(k x_i) and the mean density, over all ranks */
static PetscErrorCode Mode(SpamSim sim, PetscReal k, PetscReal *amp, PetscReal *rhomean)
{
  const PetscReal *u, *rho;
  PetscInt         n, N, stride, dim;
  PetscReal        loc[2] = {0.0, 0.0}, glob[2];

  PetscFunctionBeginUser;
  PetscCall(SpamSimGetDimension(sim, &dim));
  PetscCall(SpamSimGetLocalSize(sim, &n));
  PetscCall(SpamSimGetGlobalSize(sim, &N));
  PetscCall(SpamSimGetStateArray(sim, &u, &stride));
  PetscCall(SpamSimGetDensity(sim, &rho));
  for (PetscInt p = 0; p < n; p++) {
    loc[0] += u[p * stride + dim] * PetscSinReal(k * u[p * stride]);
    loc[1] += rho[p];
  }
  PetscCall(SpamSimRestoreStateArray(sim, &u));
  PetscCall(MPIU_Allreduce(loc, glob, 2, MPIU_REAL, MPIU_SUM, PetscObjectComm((PetscObject)sim)));
  *amp     = 2.0 * glob[0] / N;
  *rhomean = glob[1] / N;
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  SpamSim    sim;
  PetscReal  periods = 2.5, tol = 0.02, disp_tol = 1e-4, h = 1.5, mass = 1.0, S = 0.0, cdisp, reldisp, spacing = 1.0, A = 0.0, rho0 = 1.0, c0 = 10.0, gamma = 7.0, dt = 0.0, k, t, a, aprev, rho, rhomin = PETSC_MAX_REAL, rhomax = 0.0, tfirst = -1.0, tlast = -1.0, omega, cmeas, cth, rel;
  char       kname[64] = "lucy";
  SpamKernel kern;
  PetscInt   nlat = 0, K = 1, ncross = 0, nmax = 1, dim;

  PetscCall(SpamInitialize(&argc, &argv, NULL, help)); /* -options_file as spam reads it */
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-periods", &periods, NULL));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-tol", &tol, NULL));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-disp_tol", &disp_tol, NULL));
  /* the scene's own parameters, for the wave number and the theory */
  PetscCall(PetscOptionsGetIntArray(NULL, NULL, "-spam_lattice_n", &nlat, &nmax, NULL));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-spam_lattice_spacing", &spacing, NULL));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-spam_lattice_wave", &A, NULL));
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-spam_lattice_wave_mode", &K, NULL));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-spam_eos_tait_rho0", &rho0, NULL));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-spam_eos_tait_c0", &c0, NULL));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-spam_eos_tait_gamma", &gamma, NULL));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-ts_dt", &dt, NULL));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-spam_h", &h, NULL));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-spam_mass", &mass, NULL));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-spam_kernel", kname, sizeof(kname), NULL));
  PetscCheck(nlat > 0 && A != 0.0 && dt > 0.0, PETSC_COMM_WORLD, PETSC_ERR_USER, "Run a 1D lattice wave scene (-spam_lattice_n N -spam_lattice_wave A -ts_dt DT), e.g. -options_file share/scenes/tait_wave.opts");

  PetscCall(SpamSimCreate(PETSC_COMM_WORLD, &sim));
  PetscCall(SpamSimSetFromOptions(sim));
  PetscCall(SpamSimSetUp(sim));
  PetscCall(SpamSimGetDimension(sim, &dim));
  PetscCheck(dim == 1, PETSC_COMM_WORLD, PETSC_ERR_USER, "The wave test is one-dimensional: -spam_dim 1");
  k = 2.0 * PETSC_PI * K / (nlat * spacing);
  PetscCall(Mode(sim, k, &aprev, &rho));
  PetscCheck(PetscAbsReal(rho - rho0) <= 1e-9 * rho0, PETSC_COMM_WORLD, PETSC_ERR_USER, "The SPH density %.12g of the lattice is not -spam_eos_tait_rho0 %g: choose -spam_mass for it", (double)rho, (double)rho0);
  cth = c0 * PetscPowReal(rho / rho0, 0.5 * (gamma - 1.0)); /* sqrt(dP/drho) = c0 (rho/rho0)^((gamma-1)/2) */
  t   = 0.0;
  while (t < periods * 2.0 * PETSC_PI / (k * cth)) {
    PetscReal tnew;

    PetscCall(SpamSimStep(sim, 1));
    PetscCall(SpamSimGetTime(sim, &tnew));
    PetscCall(Mode(sim, k, &a, &rho));
    rhomin = PetscMin(rhomin, rho);
    rhomax = PetscMax(rhomax, rho);
    if ((aprev > 0.0) != (a > 0.0)) {
      PetscReal tc = t + (tnew - t) * aprev / (aprev - a);

      if (ncross == 0) tfirst = tc;
      tlast = tc;
      ncross++;
    }
    aprev = a;
    t     = tnew;
  }
  /* SPH's discrete dispersion relation for this lattice */
  PetscCall(SpamKernelCreate(kname, 1, h, &kern));
  for (PetscInt j = 1; j * spacing < h; j++) {
    PetscReal w, dw;

    SpamKernelEvaluate(kern, j * spacing, &w, &dw);
    S -= 2.0 * dw * PetscSinReal(k * j * spacing);
  }
  PetscCall(SpamKernelDestroy(&kern));
  cdisp = cth * mass * S / (k * rho0);
  PetscCheck(ncross >= 3, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "Only %" PetscInt_FMT " zero crossings of the wave's amplitude in %g periods: no sound wave", ncross, (double)periods);
  omega   = PETSC_PI * (ncross - 1) / (tlast - tfirst);
  cmeas   = omega / k;
  rel     = (cmeas - cth) / cth;
  reldisp = (cmeas - cdisp) / cdisp;
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "sound wave: N = %" PetscInt_FMT ", K = %" PetscInt_FMT ", k = %.6g, amplitude %g, %" PetscInt_FMT " zero crossings to t = %.4g; mean SPH density %.12g (range over the run %.3g)\n", nlat, K, (double)k, (double)A, ncross, (double)t, (double)rho, (double)(rhomax - rhomin)));
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "sound wave: measured speed omega/k = %.6f, sqrt(dP/drho) = %.6f, relative error %+.3e (tolerance %g)\n", (double)cmeas, (double)cth, (double)rel, (double)tol));
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "sound wave: SPH's discrete dispersion predicts %.6f; measured relative to it %+.3e (tolerance %g)\n", (double)cdisp, (double)reldisp, (double)disp_tol));
  PetscCall(SpamSimDestroy(&sim));
  PetscCheck(PetscAbsReal(reldisp) <= disp_tol, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "The sound speed %.6g differs from SPH's discrete dispersion %.6g by %.3e relative, more than %g", (double)cmeas, (double)cdisp, (double)reldisp, (double)disp_tol);
  PetscCheck(PetscAbsReal(rel) <= tol, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "The sound speed %.6g differs from sqrt(dP/drho) = %.6g by %.3e relative, more than %g", (double)cmeas, (double)cth, (double)rel, (double)tol);
  PetscCall(PetscFinalize());
  return 0;
}
