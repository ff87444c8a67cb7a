/* A one-dimensional shock tube without boundaries: a periodic box of length L holding two mirrored Riemann
   problems. The left state (rho_L, P_L) fills the middle half [L/4, 3L/4], the right state (rho_R, P_R) the
   outer halves, everything at rest. All particles have one mass, m = rho_L L / (2 n) for n particles in the
   middle half, so the spacings differ by rho_L / rho_R (8 for Sod's problem). Each side's e solves
   P(rho, e) = P of the EOS (for -spam_eos gamma: e = P / ((gamma - 1) rho)). By symmetry the planes x = L/2
   and x = 0 act as reflecting walls: [L/2, L] is Sod's tube with its diaphragm at 3L/4 until a wave reaches
   x = L/2 or x = L (for L = 2: Sod's [0, 1] with the diaphragm at 0.5, valid beyond t = 0.2). */
#include <petsc/private/petscimpl.h>
#include <spam/impl/parallelimpl.h>
#include <spam/impl/termimpl.h>
#include <spam/impl/modelimpl.h>
#include <spam/impl/ioimpl.h>
#include <spam/impl/monitorimpl.h>
#include <spam/impl/lyapunovimpl.h>
#include <spam/impl/sceneimpl.h>
#include <spam/impl/utilimpl.h>

typedef struct {
  PetscInt  n, nright; /* particles in the middle (left-state) half and in the outer (right-state) halves */
  PetscInt  nvals[2];  /* values given to -spam_tube_left and -spam_tube_right */
  PetscReal length;
  PetscReal left[2], right[2]; /* rho, P */
  PetscReal eleft, eright;     /* their specific internal energies */
} Tube;

/* e with P(rho, e) = P, by Newton's method on the EOS (one step for a gas whose P is linear in e). */
static PetscErrorCode TubeEnergy(SpamSim sim, PetscReal rho, PetscReal P, const char side[], PetscReal *e)
{
  SpamModel *model = SpamSimModel(sim);
  SpamEOS    eos   = model->eos;
  PetscReal  x     = 1.0, Prho2, p, T, dPdrho, dPde, dTdrho, dTde;
  PetscInt   it;

  PetscFunctionBegin;
  if (!eos->energy_dependent) {
    char names[512];
    PetscCall(SpamRegistryNamesFiltered(SpamEOSList, SpamEOSTypeIsEnergyDependent, "or", names, sizeof(names)));
    SETERRQ(PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_INCOMP, "-spam_scene tube sets e from P and rho, but the pressure of -spam_eos %s does not depend on e: use -spam_eos %s (the equations of state whose pressure does)", eos->type, names);
  }
  for (it = 0; it < 50; it++) {
    (void)eos->state(eos, rho, x, &Prho2, &p, &T);
    eos->derivatives(eos, rho, x, &dPdrho, &dPde, &dTdrho, &dTde);
    PetscCheck(dPde > 0.0, PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_INCOMP, "-spam_eos %s: P does not grow with e at rho = %g, so -spam_tube_%s cannot set e from P", eos->type, (double)rho, side);
    x -= (p - P) / dPde;
    if (PetscAbsReal(p - P) <= 1e-14 * PetscAbsReal(P)) break;
  }
  PetscCheck(it < 50 && x > 0.0, PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_OUTOFRANGE, "-spam_tube_%s %g,%g: no positive e gives this pressure with -spam_eos %s", side, (double)rho, (double)P, eos->type);
  *e = x;
  PetscFunctionReturn(0);
}

static PetscErrorCode TubeSetFromOptions(SpamSim sim, PetscOptionItems *PetscOptionsObject)
{
  SpamScene *scene = SpamSimScene(sim);
  Tube      *tb    = (Tube *)scene->data;
  PetscInt   two;
  PetscBool  flg;
  PetscReal  mass;

  PetscFunctionBegin;
  PetscOptionsHeadBegin(PetscOptionsObject, "Shock-tube scene options");
  PetscCall(PetscOptionsInt("-spam_tube_n", "Particles in the middle half (the left state)", "SpamSceneCreate_Tube", tb->n, &tb->n, NULL));
  two = 2;
  PetscCall(PetscOptionsRealArray("-spam_tube_left", "Left state rho,P (the middle half)", "SpamSceneCreate_Tube", tb->left, &two, &flg));
  tb->nvals[0] = flg ? two : 2;
  two          = 2;
  PetscCall(PetscOptionsRealArray("-spam_tube_right", "Right state rho,P (the outer halves)", "SpamSceneCreate_Tube", tb->right, &two, &flg));
  tb->nvals[1] = flg ? two : 2;
  PetscCall(PetscOptionsReal("-spam_tube_length", "Length L of the periodic box (two tubes of L/2)", "SpamSceneCreate_Tube", tb->length, &tb->length, NULL));
  PetscOptionsHeadEnd();
  /* the scene fixes the mass (checked in TubeBuild); the EOS, made with the mass of -spam_mass, is made again with it */
  if (tb->n < 1 || !(tb->length > 0.0) || !(tb->left[0] > 0.0)) PetscFunctionReturn(0);
  mass = tb->left[0] * tb->length / (2.0 * tb->n);
  PetscCall(SpamModelSetMass(sim, mass, PetscOptionsObject));
  PetscFunctionReturn(0);
}

static PetscErrorCode TubeView(SpamSim sim, PetscViewer viewer)
{
  SpamModel *model = SpamSimModel(sim);
  SpamScene *scene = SpamSimScene(sim);
  Tube      *tb    = (Tube *)scene->data;
  PetscReal  dl = 0.5 * tb->length / tb->n, dr = tb->nright ? 0.5 * tb->length / tb->nright : 0.0;

  PetscFunctionBegin;
  if (!tb->nright) PetscFunctionReturn(0); /* before the build */
  PetscCall(PetscViewerASCIIPrintf(viewer, "shock tube: periodic length %g, left state rho %g, P %g, e %g in [%g, %g] (%" PetscInt_FMT " particles, spacing %g = h / %g); right state rho %g, P %g, e %g outside (%" PetscInt_FMT " particles, spacing %g = h / %g)\n",
                                   (double)tb->length, (double)tb->left[0], (double)tb->left[1], (double)tb->eleft, (double)(0.25 * tb->length), (double)(0.75 * tb->length), tb->n, (double)dl, (double)(model->h / dl), (double)tb->right[0], (double)tb->right[1],
                                   (double)tb->eright, tb->nright, (double)dr, (double)(model->h / dr)));
  PetscFunctionReturn(0);
}

static PetscErrorCode TubeDestroy(SpamSim sim)
{
  SpamScene *scene = SpamSimScene(sim);

  PetscFunctionBegin;
  PetscCall(PetscFree(scene->data));
  PetscFunctionReturn(0);
}

/* Each rank makes the particles whose index is congruent to its rank; migration then places them. */
static PetscErrorCode TubeBuild(SpamSim sim)
{
  SpamParticles *particles = SpamSimParticles(sim);
  SpamModel     *model     = SpamSimModel(sim);
  SpamScene     *scene     = SpamSimScene(sim);
  Tube          *tb        = (Tube *)scene->data;
  MPI_Comm       comm      = PetscObjectComm((PetscObject)sim);
  PetscMPIInt    rank, size;
  PetscInt       nvar = 3, ntot, nloc = 0, *id, *type;
  PetscReal     *u, L = tb->length, dl, dr, ratio;
  PetscBool      flg;

  PetscFunctionBegin;
  PetscCheck(tb->nvals[0] == 2 && tb->nvals[1] == 2, PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_SIZ, "-spam_tube_left and -spam_tube_right take rho,P: two values each, got %" PetscInt_FMT " and %" PetscInt_FMT, tb->nvals[0], tb->nvals[1]);
  PetscCheck(tb->n >= 2, PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_OUTOFRANGE, "-spam_tube_n must be at least 2, got %" PetscInt_FMT, tb->n);
  PetscCheck(tb->length > 0.0 && !PetscIsInfOrNanReal(tb->length), PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_OUTOFRANGE, "-spam_tube_length must be positive, got %g", (double)tb->length);
  PetscCheck(tb->left[0] > 0.0 && tb->right[0] > 0.0 && tb->left[1] > 0.0 && tb->right[1] > 0.0, PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_OUTOFRANGE, "-spam_tube_left and -spam_tube_right take a positive density and pressure rho,P each");
  PetscCheck(model->dim == 1, PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_INCOMP, "-spam_scene tube is one-dimensional: use -spam_dim 1, got %" PetscInt_FMT, model->dim);
  /* equal masses: the outer halves hold n rho_R / rho_L particles, which must be (nearly) a whole number */
  ratio      = tb->n * tb->right[0] / tb->left[0];
  tb->nright = (PetscInt)PetscFloorReal(ratio + 0.5);
  PetscCheck(tb->nright >= 1 && PetscAbsReal(tb->nright - ratio) <= 1e-3 * ratio, PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_INCOMP, "-spam_tube_n %" PetscInt_FMT " puts %g equal-mass particles in the right state (rho %g against %g): choose -spam_tube_n so that n rho_R / rho_L is a whole number (a multiple of 8 for Sod's densities)", tb->n, (double)ratio,
             (double)tb->right[0], (double)tb->left[0]);
  PetscCall(PetscOptionsHasName(((PetscObject)sim)->options, ((PetscObject)sim)->prefix, "-spam_mass", &flg));
  PetscCheck(!flg, PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_INCOMP, "-spam_scene tube sets the particle mass to rho_L L / (2 n) from -spam_tube_left, -spam_tube_length and -spam_tube_n: drop -spam_mass");
  dl = 0.5 * L / tb->n;
  dr = 0.5 * L / tb->nright;
  PetscCall(TubeEnergy(sim, tb->left[0], tb->left[1], "left", &tb->eleft));
  PetscCall(TubeEnergy(sim, tb->right[0], tb->right[1], "right", &tb->eright));
  ntot = tb->n + tb->nright;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  particles->box_lo[0]   = 0.0;
  particles->box_hi[0]   = L;
  particles->periodic[0] = PETSC_TRUE;
  PetscCall(PetscMalloc3(nvar * (ntot / size + 1), &u, ntot / size + 1, &id, ntot / size + 1, &type));
  for (PetscInt g = rank; g < ntot; g += size) {
    PetscReal *up = &u[nloc * nvar];
    if (g < tb->n) {
      up[0] = 0.25 * L + (g + 0.5) * dl;
      up[2] = tb->eleft;
    } else {
      up[0] = 0.75 * L + (g - tb->n + 0.5) * dr;
      if (up[0] >= L) up[0] -= L;
      up[2] = tb->eright;
    }
    up[1]      = 0.0;
    id[nloc]   = g;
    type[nloc] = model->default_type;
    nloc++;
  }
  PetscCall(SpamSimAddParticles(sim, nloc, u, id, type, NULL));
  PetscCall(PetscFree3(u, id, type));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamSceneCreate_Tube(SpamSim sim)
{
  SpamScene *scene = SpamSimScene(sim);
  Tube      *tb;

  PetscFunctionBegin;
  PetscCall(PetscNew(&tb));
  tb->n                     = 400;
  tb->length                = 2.0;
  tb->left[0]               = 1.0;
  tb->left[1]               = 1.0;
  tb->right[0]              = 0.125;
  tb->right[1]              = 0.1;
  scene->data               = tb;
  scene->ops.setfromoptions = TubeSetFromOptions;
  scene->ops.build          = TubeBuild;
  scene->ops.view           = TubeView;
  scene->ops.destroy        = TubeDestroy;
  PetscFunctionReturn(0);
}
