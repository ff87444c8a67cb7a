/* The linearised passes of the exact Jacobian-vector product J(u) delta (-spam_lyapunov_jvp exact), for K tangent
   vectors at once, on the stage the base state's RHS left behind (pair table with w'/r, rho, P/rho^2 of owned
   particles and ghosts) and a linearised stage (SpamLinearStage: the tangent records, then the linearised fields
   of each pass), driving the pair kinds' linearisations (pairs/kinds.h). Compute only: the sequencer
   (SpamPipelineJVP, model/pipeline.c) orders them and refreshes the linearised fields on the ghosts between them:
     d rho_i = sum_j m_j w'_ij/r_ij r_ij . (dx_i - dx_j)  the density pass's pairs (SpamIactDensityJVP)
     d(P/rho^2)_i = a_rho d rho_i + a_e de_i, d kT_i     the EOS's linear function and derivatives
     d grad v, d grad T; d(sigma/rho^2), d(Q/rho^2)      viscous or conducting: the gradient pass's pairs
     d(dx/dt) = dv; d(dv/dt), d(de/dt)                   the rates pass's pairs
   Walls are neighbours of fixed state: their tangent components are zero, yet their density moves with their
   fluid neighbours, so their d rho and d(P/rho^2) enter their partners' rates. Each pair's geometry is formed
   once for all K vectors, so the product costs about one pair sweep per vector, not two RHS evaluations. */
#include "kinds.h"

/* d rho of the owned particles, then (d rho, d(P/rho^2), d kT) of owned particles and ghosts into lin->dd (3 K a
   particle). */
PetscErrorCode SpamPassDensityJVP(const SpamModel *model, const SpamStage *st, SpamLinearStage *lin)
{
  const PetscReal     *tan = lin->tan;
  const SpamPairTable *pt  = &st->pairs;
  const PetscInt       K = lin->K, nv = (2 * model->dim + 1), dim = model->dim, n = st->nown, *type = st->ptype;
  const PetscReal     *x = st->rec, *tm = model->type_mass, m = model->mass;
  PetscReal           *dd = lin->dd;

  PetscFunctionBegin;
  PetscCall(PetscArrayzero(dd, n * K * 3));
  for (PetscInt q = 0; q < pt->npairs; q++) {
    PetscInt  i = pt->i[q], j = pt->j[q];
    PetscReal dx[SPAM_MAX_DIM], mi, mj;
    if (!SpamPairKindActive(model, SPAM_PASS_DENSITY, -1, type, i, j)) continue;
    for (PetscInt d = 0; d < dim; d++) dx[d] = x[i * nv + d] - x[j * nv + d];
    mj = model->mass_typed ? tm[type[j]] : m; /* i's sum takes m_j, j's m_i */
    mi = model->mass_typed ? tm[type[i]] : m;
    for (PetscInt k = 0; k < K; k++) {
      const PetscReal *ti = &tan[(i * K + k) * nv], *tj = &tan[(j * K + k) * nv];
      PetscReal        ddx[SPAM_MAX_DIM];
      for (PetscInt d = 0; d < dim; d++) ddx[d] = ti[d] - tj[d];
      dd[(i * K + k) * 3] += SpamIactDensityJVP(dim, mj, dx, pt->dwr[q], ddx);
      if (q < pt->nsym) dd[(j * K + k) * 3] += SpamIactDensityJVP(dim, mi, dx, pt->dwr[q], ddx);
    }
  }
  for (PetscInt i = 0; i < n; i++) {
    PetscReal ar, ae, rho = st->aux[i * SPAM_NAUX + SPAM_AUX_RHO], e = x[i * nv + SPAM_E(dim)], dPdrho, dPde, dTdrho, dTde;
    model->eos->linear(model->eos, rho, e, &ar, &ae);
    model->eos->derivatives(model->eos, rho, e, &dPdrho, &dPde, &dTdrho, &dTde);
    for (PetscInt k = 0; k < K; k++) {
      PetscReal *di = &dd[(i * K + k) * 3], de = tan[(i * K + k) * nv + SPAM_E(dim)];
      di[1] = ar * di[0] + ae * de;
      di[2] = dTdrho * di[0] + dTde * de;
    }
  }
  PetscFunctionReturn(0);
}

/* Viscous or conducting: the linearised gradients of the owned particles, their linearised sigma/rho^2 and
   Q/rho^2 (delta P from the EOS's derivatives), and the ghosts'. */
PetscErrorCode SpamPassGradientsJVP(const SpamModel *model, const SpamStage *st, SpamLinearStage *lin)
{
  const PetscReal     *tan = lin->tan;
  const SpamPairTable *pt  = &st->pairs;
  const PetscInt       K = lin->K, nv = (2 * model->dim + 1), dim = model->dim, n = st->nown, ng = dim * dim + dim, nf = model->nflux, *type = st->ptype;
  const PetscReal     *x = st->rec, *aux = st->aux, *tm = model->type_mass, m = model->mass, *dd = lin->dd;
  PetscReal           *dgrad = lin->dgrad;

  PetscFunctionBegin;
  PetscCall(PetscArrayzero(dgrad, n * K * ng));
  for (PetscInt q = 0; q < pt->npairs; q++) {
    PetscInt         i = pt->i[q], j = pt->j[q];
    const PetscReal *ai = &aux[i * SPAM_NAUX], *aj = &aux[j * SPAM_NAUX];
    PetscReal        dx[SPAM_MAX_DIM], r2          = 0.0, r, d2wr, rhoij, mi, mj;
    if (!SpamPairKindActive(model, SPAM_PASS_GRADIENTS, -1, type, i, j)) continue;
    for (PetscInt d = 0; d < dim; d++) {
      dx[d] = x[i * nv + d] - x[j * nv + d];
      r2 += dx[d] * dx[d];
    }
    r     = PetscSqrtReal(r2);
    d2wr  = (SpamKernelSecond(model->kernel, r) - pt->dwr[q]) / r2;
    rhoij = SpamIactPairDensity(model->transport_params->rho_mean, ai[SPAM_AUX_RHO], aj[SPAM_AUX_RHO]);
    mj    = model->mass_typed ? tm[type[j]] : m; /* i's sum takes m_j, j's m_i */
    mi    = model->mass_typed ? tm[type[i]] : m;
    for (PetscInt k = 0; k < K; k++) {
      const PetscReal *ti = &tan[(i * K + k) * nv], *tj = &tan[(j * K + k) * nv], *di = &dd[(i * K + k) * 3], *dj = &dd[(j * K + k) * 3];
      PetscReal        ddx[SPAM_MAX_DIM], ddv[SPAM_MAX_DIM], g[SPAM_MAX_DIM * SPAM_MAX_DIM + SPAM_MAX_DIM], drhoij;
      for (PetscInt d = 0; d < dim; d++) {
        ddx[d] = ti[d] - tj[d];
        ddv[d] = ti[SPAM_V(dim) + d] - tj[SPAM_V(dim) + d];
      }
      drhoij = SpamIactPairDensityJVP(model->transport_params->rho_mean, ai[SPAM_AUX_RHO], aj[SPAM_AUX_RHO], di[0], dj[0]);
      SpamIactGradientsJVP(dim, mj, dx, pt->dwr[q], d2wr, &x[i * nv + SPAM_V(dim)], &x[j * nv + SPAM_V(dim)], ai[SPAM_AUX_T], aj[SPAM_AUX_T], rhoij, ddx, ddv, di[2], dj[2], drhoij, g);
      for (PetscInt c = 0; c < ng; c++) dgrad[(i * K + k) * ng + c] += g[c];
      if (q < pt->nsym) {
        if (model->mass_typed) SpamIactGradientsJVP(dim, mi, dx, pt->dwr[q], d2wr, &x[i * nv + SPAM_V(dim)], &x[j * nv + SPAM_V(dim)], ai[SPAM_AUX_T], aj[SPAM_AUX_T], rhoij, ddx, ddv, di[2], dj[2], drhoij, g);
        for (PetscInt c = 0; c < ng; c++) dgrad[(j * K + k) * ng + c] += g[c];
      }
    }
  }
  for (PetscInt i = 0; i < n; i++) {
    const PetscReal *a = &aux[i * SPAM_NAUX];
    PetscReal        dPdrho, dPde, dTdrho, dTde;
    model->eos->derivatives(model->eos, a[SPAM_AUX_RHO], x[i * nv + SPAM_E(dim)], &dPdrho, &dPde, &dTdrho, &dTde);
    for (PetscInt k = 0; k < K; k++) {
      PetscReal  drho = dd[(i * K + k) * 3], dP = dPdrho * drho + dPde * tan[(i * K + k) * nv + SPAM_E(dim)];
      PetscReal *fl = &lin->dflux[(i * K + k) * nf];
      SpamIactStressJVP(dim, model->transport_params->eta, model->transport_params->eta_v, model->transport_params->kappa, a[SPAM_AUX_RHO], a[SPAM_AUX_P], &st->grad[i * ng], &dgrad[(i * K + k) * ng], drho, dP, fl, fl + model->nsig);
    }
  }
  PetscFunctionReturn(0);
}

/* One member's (self's) linearised pair rates for all K vectors, added to drate with fsign on the forces (+1 for
   i, -1 for j); other >= 0 (one mass) gives the partner -delta f and the same delta de in the same sweep. */
static inline void PairJVP(const SpamModel *model, const SpamStage *st, const SpamLinearStage *lin, const PetscInt dim, PetscInt kind, PetscInt q, PetscInt i, PetscInt j, PetscInt self, PetscInt other, const PetscReal dx[], PetscReal r, PetscReal m_other, PetscReal invm_self, PetscReal fsign, const PetscReal tan[], PetscReal drate[])
{
  const PetscInt   K = lin->K, nv = 2 * dim + 1, nf = model->nflux;
  const PetscReal *dd = lin->dd;
  PetscReal        dwr, d2wr;

  SpamPairKindRatesJVPGeometry(model, st, kind, q, i, j, r, &dwr, &d2wr);
  for (PetscInt k = 0; k < K; k++) {
    const PetscReal *ti = &tan[(i * K + k) * nv], *tj = &tan[(j * K + k) * nv];
    const PetscReal *dfi = model->transport ? &lin->dflux[(i * K + k) * nf] : NULL, *dfj = model->transport ? &lin->dflux[(j * K + k) * nf] : NULL;
    PetscReal       *ds = &drate[(self * K + k) * nv];
    PetscReal        df[SPAM_MAX_DIM], dde = 0.0, dheat = 0.0;
    SpamPairKindRatesJVP(model, st, dim, kind, i, j, dx, dwr, d2wr, m_other, invm_self, ti, tj, dd[(i * K + k) * 3 + 1], dd[(j * K + k) * 3 + 1], dfi, dfj, df, &dde, &dheat);
    /* the heat goes from one member to the other: + for i, - for j, as fsign */
    for (PetscInt d = 0; d < dim; d++) ds[SPAM_V(dim) + d] += fsign * df[d];
    ds[SPAM_E(dim)] += dde + fsign * dheat;
    if (other >= 0) {
      PetscReal *dt = &drate[(other * K + k) * nv];
      for (PetscInt d = 0; d < dim; d++) dt[SPAM_V(dim) + d] -= fsign * df[d];
      dt[SPAM_E(dim)] += dde - fsign * dheat;
    }
  }
}

/* The linearised rates pass over the pair table, for a constant dim (compiled once per dimension, loops
   unrolled, as the RHS's own passes). */
static inline void RatesPairsJVP(const SpamModel *model, const SpamStage *st, const SpamLinearStage *lin, const PetscInt dim, const PetscReal tan[], PetscReal rate[])
{
  const SpamPairTable *pt = &st->pairs;
  const PetscInt       nv = 2 * dim + 1, *type = st->ptype;
  const PetscReal     *x = st->rec, *tm = model->type_mass, m = model->mass;

  for (PetscInt q = 0; q < pt->npairs; q++) {
    PetscInt  i = pt->i[q], j = pt->j[q], kind = SpamPairKindOf(model, SPAM_PASS_RATES, -1, type, i, j);
    PetscReal dx[SPAM_MAX_DIM], r2 = 0.0, r, mi, mj;
    if (!SpamPairKindActs(kind)) continue;
    for (PetscInt d = 0; d < dim; d++) {
      dx[d] = x[i * nv + d] - x[j * nv + d];
      r2 += dx[d] * dx[d];
    }
    r  = PetscSqrtReal(r2);
    mj = model->mass_typed ? tm[type[j]] : m;
    mi = model->mass_typed ? tm[type[i]] : m;
    if (!model->mass_typed) PairJVP(model, st, lin, dim, kind, q, i, j, i, q < pt->nsym ? j : -1, dx, r, m, 1.0 / m, 1.0, tan, rate);
    else {
      PairJVP(model, st, lin, dim, kind, q, i, j, i, -1, dx, r, mj, 1.0 / mi, 1.0, tan, rate);
      if (q < pt->nsym) PairJVP(model, st, lin, dim, kind, q, i, j, j, -1, dx, r, mi, 1.0 / mj, -1.0, tan, rate);
    }
  }
}

/* The linearised rates: d(dx/dt) = dv, and the pair sums of d(dv/dt), d(de/dt) into rate[(p K + k) nvar + c]. */
PetscErrorCode SpamPassRatesJVP(const SpamModel *model, const SpamStage *st, const SpamLinearStage *lin, PetscReal rate[])
{
  const PetscInt   K = lin->K, dim = model->dim, nv = 2 * dim + 1, n = st->nown;
  const PetscReal *tan = lin->tan;

  PetscFunctionBegin;
  for (PetscInt p = 0; p < n; p++)
    for (PetscInt k = 0; k < K; k++) {
      PetscReal *rp = &rate[(p * K + k) * nv];
      for (PetscInt d = 0; d < dim; d++) {
        rp[SPAM_X(dim) + d] = tan[(p * K + k) * nv + SPAM_V(dim) + d];
        rp[SPAM_V(dim) + d] = 0.0;
      }
      rp[SPAM_E(dim)] = 0.0;
    }
  if (dim == 2) RatesPairsJVP(model, st, lin, 2, tan, rate);
  else if (dim == 3) RatesPairsJVP(model, st, lin, 3, tan, rate);
  else RatesPairsJVP(model, st, lin, 1, tan, rate);
  PetscFunctionReturn(0);
}

/* The phase-space compression tr J (lyapunov/trace.c states it), per owned particle of the stage into tr[] (may be
   NULL), this rank's sum into *loc: one sweep over the stage's lists, with the densities rho of owned particles and
   ghosts at the stage's records. */
PetscErrorCode SpamPairsSweepTrace(const SpamModel *model, const SpamStage *st, const PetscReal rho[], PetscReal tr[], PetscReal *loc)
{
  const SpamNeighbors *nb  = st->nbr;
  const PetscInt       dim = model->dim, nvar = 2 * dim + 1, n = st->nown;
  const PetscInt      *type      = st->ptype;
  const PetscReal     *x         = st->rec;
  const PetscBool      transport = model->transport;
  PetscReal           *A, *G, *S, *D, cv = SpamIactTransportTraceCoefficient(dim, model->transport_params->eta, model->transport_params->eta_v);

  PetscFunctionBegin;
  *loc = 0.0;
  PetscCall(PetscCalloc4(n * dim, &A, n * dim, &G, n, &S, n, &D));
  for (PetscInt pass = 0; pass < 2; pass++) {
    const PetscInt *start = pass ? nb->one_start : nb->sym_start, *nbr = pass ? nb->one_nbr : nb->sym_nbr;
    for (PetscInt i = 0; i < n; i++)
      for (PetscInt q = start[i]; q < start[i + 1]; q++) {
        PetscInt  j = nbr[q], ti = type[i], tj            = type[j];
        PetscReal dx[SPAM_MAX_DIM], dxm[SPAM_MAX_DIM], r2 = 0.0, w, dw, dwr, mi, mj, rhoij;
        PetscBool rates, grad;
        SpamPairKindTraceParts(model, type, i, j, &rates, &grad);
        if (!rates && !grad) continue;
        for (PetscInt d = 0; d < dim; d++) {
          dx[d]  = x[i * nvar + d] - x[j * nvar + d];
          dxm[d] = -dx[d];
          r2 += dx[d] * dx[d];
        }
        SpamKernelEvaluateClamped(model->kernel, PetscSqrtReal(r2), &w, &dw); /* zero out of range */
        if (dw == 0.0) continue;
        dwr = dw / PetscSqrtReal(r2);
        mi  = model->mass_typed ? model->type_mass[ti] : model->mass;
        mj  = model->mass_typed ? model->type_mass[tj] : model->mass;
        if (rates) {
          PetscReal e = SpamIactEulerTraceE(dim, 1.0, dx, dwr, &x[i * nvar + SPAM_V(dim)], &x[j * nvar + SPAM_V(dim)]);
          D[i] += mj * e;
          if (!pass) D[j] += mi * e;
        }
        if (!transport) continue;
        /* A over the gradient pairs, G over the rate pairs, the neighbour term where j's gradient enters i's
           rates (both; the default rules give every continuum pair both) */
        rhoij = SpamIactPairDensity(model->transport_params->rho_mean, rho[i], rho[j]);
        for (PetscInt side = 0; side < (pass ? 1 : 2); side++) {
          PetscInt  a                = side ? j : i;
          PetscReal Ap[SPAM_MAX_DIM] = {0}, Gp[SPAM_MAX_DIM] = {0};
          PetscReal nbt = side ? SpamIactTransportTracePair(dim, mj, mi, dxm, dwr, rhoij, rho[i], Ap, Gp) : SpamIactTransportTracePair(dim, mi, mj, dx, dwr, rhoij, rho[j], Ap, Gp);
          for (PetscInt d = 0; d < dim; d++) {
            if (grad) A[a * dim + d] += Ap[d];
            if (rates) G[a * dim + d] += Gp[d];
          }
          if (grad && rates) S[a] += nbt;
        }
      }
  }
  for (PetscInt i = 0; i < n; i++) {
    PetscReal e = x[i * nvar + SPAM_E(dim)], dPdrho, dPde, dTdrho, dTde, t, ag = 0.0;
    if (SpamModelTypeClass(model, type[i]) != SPAM_TYPE_FLUID) continue;
    model->eos->derivatives(model->eos, rho[i], e, &dPdrho, &dPde, &dTdrho, &dTde);
    t = 0.5 * dPde / (rho[i] * rho[i]) * D[i];
    if (transport) {
      for (PetscInt d = 0; d < dim; d++) ag += A[i * dim + d] * G[i * dim + d];
      t += (cv + model->transport_params->kappa * dTde) * (ag / (rho[i] * rho[i]) + S[i]);
    }
    if (tr) tr[i] = t;
    *loc += t;
  }
  PetscCall(PetscFree4(A, G, S, D));
  PetscFunctionReturn(0);
}
