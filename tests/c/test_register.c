/* A weight function, an equation of state and a pair potential written outside the library, with the public
   header only (spam.h: SpamKernelRegister and SpamKernelSetShape, SpamEOSRegister and SpamEOSSetFunctions,
   SpamPotentialRegister and SpamPotentialSetFunction): each a copy of a built-in one, so a run with it must give
   the recorded state of the built-in one bit for bit (-compare FILE -rtol 0, the scene on the command line).
   -finalize_first empties the registries first (SpamFinalizePackage): the built-in types come back by
   themselves, the user's are unknown until registered again, and the unknown-EOS message lists the registry as it
   is: the built-ins alone after SpamFinalizePackage(), the user's EOS too once registered again. (The messages of
   the kernels and potentials, and those listing the types with a capability: ctest bad_register_*.) */
#include "state_compare.h"
#include <string.h>

static const char help[] = "User-registered kernel, EOS and potential.\n";

/* Lucy's shape, called through its pointer */
static void UserLucyShape(PetscReal q, PetscReal *f, PetscReal *dfdq)
{
  PetscReal a = 1.0 - q;

  *f    = (1.0 + 3.0 * q) * a * a * a;
  *dfdq = -12.0 * q * a * a;
}

static PetscErrorCode CreateUserLucy(SpamKernel k)
{
  const PetscReal cnorm[4] = {0.0, 5.0 / 4.0, 5.0 / PETSC_PI, 105.0 / (16.0 * PETSC_PI)};

  PetscFunctionBeginUser;
  PetscCall(SpamKernelSetShape(k, UserLucyShape, cnorm));
  PetscFunctionReturn(0);
}

/* A kernel that cannot be made: the messages listing the kernels with a capability (made one by one and asked)
   leave it out instead of raising its error in place of theirs. */
static PetscErrorCode CreateUserBroken(SpamKernel k)
{
  PetscFunctionBeginUser;
  (void)k;
  SETERRQ(PETSC_COMM_SELF, PETSC_ERR_SUP, "userbroken is a kernel that cannot be made");
}

/* the ideal gas P = rho e, kT = m e */
static PetscBool UserIdealState(const struct _p_SpamEOS *eos, PetscReal rho, PetscReal e, PetscReal *P_rho2, PetscReal *P, PetscReal *T)
{
  *P      = rho * e;
  *P_rho2 = e / rho;
  *T      = SpamEOSGetMass(eos) * e;
  return PETSC_TRUE;
}

static void UserIdealDerivatives(const struct _p_SpamEOS *eos, PetscReal rho, PetscReal e, PetscReal *dPdrho, PetscReal *dPde, PetscReal *dTdrho, PetscReal *dTde)
{
  *dPdrho = PetscMax(e, 0.0);
  *dPde   = rho;
  *dTdrho = 0.0;
  *dTde   = SpamEOSGetMass(eos);
}

static PetscErrorCode UserIdealEnergy(const struct _p_SpamEOS *eos, PetscReal rho, PetscReal T, PetscReal *e)
{
  PetscFunctionBeginUser;
  (void)rho;
  *e = T / SpamEOSGetMass(eos);
  PetscFunctionReturn(0);
}

static PetscErrorCode CreateUserIdeal(SpamEOS eos)
{
  PetscFunctionBeginUser;
  PetscCall(SpamEOSSetFunctions(eos, UserIdealState, UserIdealDerivatives, UserIdealEnergy, PETSC_TRUE));
  PetscFunctionReturn(0);
}

/* phi = 100 eps (1 - (r/sigma)^2)^4, the seed's dense-fluid potential */
static void UserQuartic(const struct _p_SpamPotential *p, PetscReal r, PetscReal *phi, PetscReal *dphi)
{
  PetscReal sigma = SpamPotentialGetSigma(p), eps = SpamPotentialGetEps(p), s = r / sigma, a;

  if (s >= 1.0) {
    *phi  = 0.0;
    *dphi = 0.0;
    return;
  }
  a     = 1.0 - s * s;
  *phi  = 100.0 * eps * a * a * a * a;
  *dphi = -800.0 * eps * a * a * a * s / sigma;
}

static PetscErrorCode CreateUserQuartic(SpamPotential p)
{
  PetscFunctionBeginUser;
  PetscCall(SpamPotentialSetFunction(p, UserQuartic, 1.0));
  PetscFunctionReturn(0);
}

/* The message of the error being raised (the first call of the handler), for the checks of its text. */
static char ErrorMessage[1024];

static PetscErrorCode RecordError(MPI_Comm comm, int line, const char *func, const char *file, PetscErrorCode n, PetscErrorType p, const char *mess, void *ctx)
{
  (void)comm;
  (void)line;
  (void)func;
  (void)file;
  (void)ctx;
  if (p == PETSC_ERROR_INITIAL) snprintf(ErrorMessage, sizeof(ErrorMessage), "%s", mess ? mess : "");
  return n;
}

/* A simulation with -spam_eos eos must refuse it as unknown, its message containing text. */
static PetscErrorCode ExpectUnknownEOS(const char eos[], const char text[])
{
  SpamSim        sim;
  PetscErrorCode ierr;

  PetscFunctionBeginUser;
  PetscCall(SpamSimCreate(PETSC_COMM_WORLD, &sim));
  PetscCall(PetscOptionsSetValue(NULL, "-spam_eos", eos));
  ErrorMessage[0] = 0;
  PetscCall(PetscPushErrorHandler(RecordError, NULL));
  ierr = SpamSimSetFromOptions(sim);
  PetscCall(PetscPopErrorHandler());
  PetscCheck(ierr == PETSC_ERR_ARG_UNKNOWN_TYPE, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "-spam_eos %s was not refused as an unknown type (error %d)", eos, (int)ierr);
  PetscCheck(strstr(ErrorMessage, text), PETSC_COMM_WORLD, PETSC_ERR_PLIB, "The message for -spam_eos %s does not say '%s': %s", eos, text, ErrorMessage);
  PetscCall(SpamSimDestroy(&sim));
  PetscFunctionReturn(0);
}

static PetscErrorCode RegisterUserTypes(void)
{
  PetscFunctionBeginUser;
  PetscCall(SpamKernelRegister("userlucy", CreateUserLucy));
  PetscCall(SpamKernelRegister("userbroken", CreateUserBroken));
  PetscCall(SpamEOSRegister("userideal", CreateUserIdeal));
  PetscCall(SpamPotentialRegister("userquartic", CreateUserQuartic));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  SpamSim   sim;
  PetscInt  steps                     = 100;
  PetscReal rtol                      = 0.0;
  PetscBool finalize_first            = PETSC_FALSE;
  char      cfile[PETSC_MAX_PATH_LEN] = "";

  PetscCall(SpamInitialize(&argc, &argv, NULL, help)); /* -options_file as spam reads it */
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-steps", &steps, NULL));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-rtol", &rtol, NULL));
  PetscCall(PetscOptionsGetBool(NULL, NULL, "-finalize_first", &finalize_first, NULL));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-compare", cfile, sizeof(cfile), NULL));
  PetscCall(SpamInitializePackage());
  PetscCall(RegisterUserTypes());
  if (finalize_first) {
    /* before: the user's EOS is listed with the built-in ones */
    PetscCall(ExpectUnknownEOS("nosuch", "Unknown equation of state -spam_eos nosuch: use ideal, isentropic, rho2m1, dense, tait, gamma or userideal"));
    PetscCall(SpamFinalizePackage());
    /* the user's EOS is gone with the registries: a simulation that names it must fail, listing the built-ins */
    PetscCall(ExpectUnknownEOS("userideal", "Unknown equation of state -spam_eos userideal: use ideal, isentropic, rho2m1, dense, tait or gamma"));
    PetscCall(RegisterUserTypes());
    PetscCall(ExpectUnknownEOS("nosuch", "use ideal, isentropic, rho2m1, dense, tait, gamma or userideal"));
    PetscCall(PetscOptionsSetValue(NULL, "-spam_eos", "userideal")); /* the run below: the user's EOS again */
  }
  PetscCall(SpamSimCreate(PETSC_COMM_WORLD, &sim));
  PetscCall(SpamSimSetFromOptions(sim));
  PetscCall(SpamSimSetUp(sim));
  PetscCall(SpamSimStep(sim, steps));
  PetscCall(StateCompare(sim, steps, cfile, rtol, PETSC_FALSE));
  PetscCall(SpamSimDestroy(&sim));
  PetscCall(PetscFinalize());
  return 0;
}
