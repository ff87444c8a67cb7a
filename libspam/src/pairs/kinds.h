/* The one table of pair kinds: which pass each kind belongs to, and what a pair of each kind contributes in each
   way the code evaluates pairs (its rates, its linearised rates, its exchange for the flux observers, its part of
   the trace of the Jacobian). Every pair dispatch (the rates pass, the observers' exchange, the exact JVP, the
   trace) goes through the functions below, so they cannot drift apart; a new kind is a row of the table and a
   branch in each function here. The functions are static inline and the loops that call them are instantiated
   for a pass's uniform kind (SpamRuleTable.uniform), so a uniform pass has no per-pair branch on the kind. */
#ifndef SPAM_PAIRS_KINDS_H
#define SPAM_PAIRS_KINDS_H

#include <spam/impl/stageimpl.h>
#include "../interact/continuum.h"
#include "../interact/md.h"
#include "../interact/transport.h"
#include "../interact/artvisc.h"

typedef struct {
  const char *name;      /* as the rule options spell it (-spam_rule_rates fluid:atom=md) */
  PetscInt    pass;      /* the pass whose pairs it sums (-1: none, allowed in every pass) */
  PetscBool   potential; /* its pairs interact through a pair potential phi: their energy phi, their virial r phi' */
  PetscBool   continuum; /* its rates are the continuum equations' (velocity- and e-dependent with transport) */
} SpamPairKindInfo;

static const SpamPairKindInfo SpamPairKindTable[SPAM_NPAIRKIND] = {
  [SPAM_PAIR_NONE]      = {"none", -1, PETSC_FALSE, PETSC_FALSE},
  [SPAM_PAIR_DENSITY]   = {"density", SPAM_PASS_DENSITY, PETSC_FALSE, PETSC_FALSE},
  [SPAM_PAIR_GRADIENT]  = {"gradient", SPAM_PASS_GRADIENTS, PETSC_FALSE, PETSC_FALSE},
  [SPAM_PAIR_CONTINUUM] = {"continuum", SPAM_PASS_RATES, PETSC_FALSE, PETSC_TRUE},
  [SPAM_PAIR_MD]        = {"md", SPAM_PASS_RATES, PETSC_TRUE, PETSC_FALSE},
};

/* The loop of a pass, selected by the pass's uniform kind (SpamRuleTable.uniform; -1 where the pairs' kinds
   differ): LOOP(kind) is the loop compiled for that one kind, so a uniform pass looks no pair up; LOOP(-1) looks
   every pair's kind up. The density and gradient passes have one kind beside none (their loops run for none too:
   the density pass builds the pair table); the rates pass has no loop where every pair is none. */
#define SPAM_PAIR_LOOP_DENSITY(uniform, LOOP) \
  do { \
    if ((uniform) == SPAM_PAIR_DENSITY) LOOP(SPAM_PAIR_DENSITY); \
    else LOOP(-1); \
  } while (0)
#define SPAM_PAIR_LOOP_GRADIENTS(uniform, LOOP) \
  do { \
    if ((uniform) == SPAM_PAIR_GRADIENT) LOOP(SPAM_PAIR_GRADIENT); \
    else LOOP(-1); \
  } while (0)
#define SPAM_PAIR_LOOP_RATES(uniform, LOOP) \
  do { \
    if ((uniform) == SPAM_PAIR_CONTINUUM) LOOP(SPAM_PAIR_CONTINUUM); \
    else if ((uniform) == SPAM_PAIR_MD) LOOP(SPAM_PAIR_MD); \
    else if ((uniform) != SPAM_PAIR_NONE) LOOP(-1); \
  } while (0)

/* Do the pairs of a kind interact through a pair potential? Of the continuum equations? */
static inline PetscBool SpamPairKindHasPotential(PetscInt kind)
{
  return SpamPairKindTable[kind].potential;
}

static inline PetscBool SpamPairKindIsContinuum(PetscInt kind)
{
  return SpamPairKindTable[kind].continuum;
}

/* The kind of the pair (i, j) in a pass: fixed >= 0 where the pass is uniform (no lookup), else the table's. */
static inline PetscInt SpamPairKindOf(const SpamModel *model, SpamPass pass, PetscInt fixed, const PetscInt type[], PetscInt i, PetscInt j)
{
  return fixed >= 0 ? fixed : (PetscInt)model->rules.kind[pass][type[i]][type[j]];
}

/* Does a pair of this kind take part in its pass (a kind other than none)? */
static inline PetscBool SpamPairKindActs(PetscInt kind)
{
  return (PetscBool)(kind != SPAM_PAIR_NONE);
}

/* Does the pair take part in the pass (a kind other than none)? */
static inline PetscBool SpamPairKindActive(const SpamModel *model, SpamPass pass, PetscInt fixed, const PetscInt type[], PetscInt i, PetscInt j)
{
  return (PetscBool)(SpamPairKindOf(model, pass, fixed, type, i, j) != SPAM_PAIR_NONE);
}

/* |r_ij|, by the same operations as the pair table's fill. */
static inline PetscReal SpamPairDistance(PetscInt dim, const PetscReal dx[])
{
  PetscReal r2 = 0.0;
  for (PetscInt d = 0; d < dim; d++) r2 += dx[d] * dx[d];
  return PetscSqrtReal(r2);
}

/* One pair's rates on one member: f to its dv/dt, de and heat to its de/dt, for the member of mass m_self whose
   partner has mass m_other (both the model's mass with one mass). The continuum forms take the partner's mass, MD
   the member's own (a = F / m_i); continuum.h states the equations. k is the pair's row in the stage's table. */
static inline void SpamPairKindRates(const SpamModel *model, const SpamStage *st, const PetscInt dim, PetscInt kind, PetscInt k, PetscInt i, PetscInt j, const PetscReal dx[], PetscReal m_other, PetscReal invm_self, PetscReal f[], PetscReal *de, PetscReal *heat)
{
  const PetscInt   nvar = 2 * dim + 1, nf = model->nflux, nsig = model->nsig;
  const PetscReal *x = st->rec, *aux = st->aux;

  if (kind == SPAM_PAIR_MD) {
    PetscReal     phi, dphi, r = SpamPairDistance(dim, dx);
    SpamPotential pot = SpamModelPairPotential(model, st->ptype[i], st->ptype[j]); /* -spam_potential unless the pair has its own */
    pot->eval(pot, r, &phi, &dphi);
    SpamIactPairForce(dim, invm_self, dx, dphi / r, f);
  } else if (model->transport) {
    const PetscReal *fli = &st->flux[i * nf], *flj = &st->flux[j * nf];
    SpamIactTransportRates(dim, m_other, dx, st->pairs.dwr[k], &x[i * nvar + SPAM_V(dim)], &x[j * nvar + SPAM_V(dim)], fli, flj, fli + nsig, flj + nsig, f, de, heat);
  } else {
    SpamIactEulerRates(dim, m_other, dx, st->pairs.dwr[k], &x[i * nvar + SPAM_V(dim)], &x[j * nvar + SPAM_V(dim)], aux[i * SPAM_NAUX + SPAM_AUX_PRHO2], aux[j * SPAM_NAUX + SPAM_AUX_PRHO2], f, de);
    /* Monaghan's artificial viscosity (-spam_artvisc_alpha, _beta): per particle it needs rho and c, on ghosts too */
    if (model->aux_c >= 0) {
      const PetscReal *ai = &aux[i * SPAM_NAUX], *aj = &aux[j * SPAM_NAUX], *xaux = st->xaux;
      const PetscInt   nx = model->nxaux, ac = model->aux_c;
      PetscReal        fav[SPAM_MAX_DIM], deav;
      SpamIactArtViscRates(dim, m_other, model->artvisc_params->alpha, model->artvisc_params->beta, model->h, dx, st->pairs.dwr[k], &x[i * nvar + SPAM_V(dim)], &x[j * nvar + SPAM_V(dim)], xaux[i * nx + ac], xaux[j * nx + ac], ai[SPAM_AUX_RHO], aj[SPAM_AUX_RHO], fav, &deav);
      for (PetscInt d = 0; d < dim; d++) f[d] += fav[d];
      *de += deav;
    }
  }
}

/* The pair's potential energy phi (md pairs; 0 for the others), for the flux observers' convective part. */
static inline PetscReal SpamPairKindPhi(const SpamModel *model, const SpamStage *st, const PetscInt dim, PetscInt kind, PetscInt i, PetscInt j, const PetscReal dx[])
{
  PetscReal     phi = 0.0, dphi;
  SpamPotential pot;

  if (kind != SPAM_PAIR_MD) return 0.0;
  pot = SpamModelPairPotential(model, st->ptype[i], st->ptype[j]); /* the pair's own, as its force */
  pot->eval(pot, SpamPairDistance(dim, dx), &phi, &dphi);
  return phi;
}

/* The pair's exchange for the flux observers: the force F on i from j and the power P from j to i (half the
   difference of the rates of change of the members' energies, which is either one's where the pair conserves
   energy): for md pairs F . (v_i + v_j)/2, for continuum pairs the rates of m (v^2/2 + e) that pass 3 gives. */
static inline void SpamPairKindExchange(const SpamModel *model, const SpamStage *st, const PetscInt dim, PetscInt kind, PetscInt k, PetscInt i, PetscInt j, const PetscReal dx[], PetscReal mi, PetscReal mj, PetscReal F[], PetscReal *P, PetscReal *phi)
{
  const PetscInt   nvar = 2 * dim + 1;
  const PetscReal *vi = &st->rec[i * nvar + SPAM_V(dim)], *vj = &st->rec[j * nvar + SPAM_V(dim)];
  PetscReal        f[SPAM_MAX_DIM], de = 0.0, heat = 0.0;

  *P = 0.0;
  SpamPairKindRates(model, st, dim, kind, k, i, j, dx, mj, 1.0 / mi, f, &de, &heat);
  for (PetscInt d = 0; d < dim; d++) F[d] = mi * f[d];
  *phi = SpamPairKindPhi(model, st, dim, kind, i, j, dx);
  if (kind == SPAM_PAIR_MD) {
    for (PetscInt d = 0; d < dim; d++) *P += 0.5 * F[d] * (vi[d] + vj[d]);
  } else {
    PetscReal Ei = mi * (de + heat), Ej, dej = 0.0, heatj = 0.0, fj[SPAM_MAX_DIM];
    SpamPairKindRates(model, st, dim, kind, k, i, j, dx, mi, 1.0 / mj, fj, &dej, &heatj); /* j's share, as pass 3 forms it */
    Ej = mj * (dej - heatj);
    for (PetscInt d = 0; d < dim; d++) {
      Ei += F[d] * vi[d];
      Ej -= mj * fj[d] * vj[d];
    }
    *P = 0.5 * (Ei - Ej);
  }
}

/* The linearised rates need w'/r and (w'' - w'/r)/r^2 of the pair (of the potential for md pairs, of the
   weight function for the others), formed once for all tangent vectors. */
static inline void SpamPairKindRatesJVPGeometry(const SpamModel *model, const SpamStage *st, PetscInt kind, PetscInt q, PetscInt i, PetscInt j, PetscReal r, PetscReal *dwr, PetscReal *d2wr)
{
  if (kind == SPAM_PAIR_MD) {
    SpamPotential pot = SpamModelPairPotential(model, st->ptype[i], st->ptype[j]); /* -spam_potential unless the pair has its own */
    PetscReal     phi, dphi, d2phi = pot->second(pot, r);
    pot->eval(pot, r, &phi, &dphi);
    *dwr  = dphi / r;
    *d2wr = (d2phi - *dwr) / (r * r);
  } else {
    *dwr  = st->pairs.dwr[q];
    *d2wr = (SpamKernelSecond(model->kernel, r) - *dwr) / (r * r);
  }
}

/* One pair's linearised rates on one member for one tangent vector: the tangent records ti, tj of the members,
   their linearised P/rho^2 (dai, daj) and linearised sigma/rho^2, Q/rho^2 (dfi, dfj: transport only) into df,
   dde and dheat. */
static inline void SpamPairKindRatesJVP(const SpamModel *model, const SpamStage *st, const PetscInt dim, PetscInt kind, PetscInt i, PetscInt j, const PetscReal dx[], PetscReal dwr, PetscReal d2wr, PetscReal m_other, PetscReal invm_self, const PetscReal ti[], const PetscReal tj[], PetscReal dai, PetscReal daj, const PetscReal dfi[], const PetscReal dfj[], PetscReal df[], PetscReal *dde, PetscReal *dheat)
{
  const PetscInt   nv = 2 * dim + 1, nf = model->nflux, nsig = model->nsig;
  const PetscReal *x = st->rec, *aux = st->aux;
  PetscReal        ddx[SPAM_MAX_DIM], ddv[SPAM_MAX_DIM];

  for (PetscInt d = 0; d < dim; d++) {
    ddx[d] = ti[d] - tj[d];
    ddv[d] = ti[SPAM_V(dim) + d] - tj[SPAM_V(dim) + d];
  }
  if (kind == SPAM_PAIR_MD) SpamIactPairForceJVP(dim, invm_self, dx, dwr, d2wr, ddx, df);
  else if (model->transport) {
    const PetscReal *fi = &st->flux[i * nf], *fj = &st->flux[j * nf];
    SpamIactTransportRatesJVP(dim, m_other, dx, dwr, d2wr, &x[i * nv + SPAM_V(dim)], &x[j * nv + SPAM_V(dim)], fi, fj, fi + nsig, fj + nsig, ddx, ddv, dfi, dfj, dfi + nsig, dfj + nsig, df, dde, dheat);
  } else SpamIactEulerRatesJVP(dim, m_other, dx, dwr, d2wr, &x[i * nv + SPAM_V(dim)], &x[j * nv + SPAM_V(dim)], aux[i * SPAM_NAUX + SPAM_AUX_PRHO2], aux[j * SPAM_NAUX + SPAM_AUX_PRHO2], ddx, ddv, dai, daj, df, dde);
}

/* Which parts of the trace of the Jacobian the pair carries: its rates (continuum pairs: the e-dependence of
   P/rho^2, and with transport the v- and e-dependence through the gradients) and its gradients. MD pairs depend
   on positions alone and carry none. */
static inline void SpamPairKindTraceParts(const SpamModel *model, const PetscInt type[], PetscInt i, PetscInt j, PetscBool *rates, PetscBool *grad)
{
  *rates = (PetscBool)(model->rules.kind[SPAM_PASS_RATES][type[i]][type[j]] == SPAM_PAIR_CONTINUUM);
  *grad  = (PetscBool)(model->transport && model->rules.kind[SPAM_PASS_GRADIENTS][type[i]][type[j]] == SPAM_PAIR_GRADIENT);
}

#endif
