"""The exact solution of the Riemann problem of a gamma-law ideal gas, P = (gamma - 1) rho e (pure numpy).

Toro, "Riemann Solvers and Numerical Methods for Fluid Dynamics", 3rd ed., chapter 4: the pressure p* of
the star region by Newton iteration on f(p) = f_L(p) + f_R(p) + u_R - u_L = 0 (eq. 4.5; the two-rarefaction
guess 4.46), the star velocity u* (4.9), then the solution at x/t sampled through the left wave (shock or
rarefaction), the contact and the right wave (section 4.5).

    from riemann import RiemannProblem
    rp = RiemannProblem((1.0, 0.0, 1.0), (0.125, 0.0, 0.1), gamma=1.4)   # (rho, u, p) left and right
    rp.p_star, rp.u_star                                                 # 0.30313, 0.92745 (Toro table 4.3)
    rho, u, p = rp.sample((x - x0) / t)                                  # arrays

Run as a script, it prints Sod's star region and the positions of the waves at t = 0.2.
"""
import math

import numpy as np


class RiemannProblem:
    """Left and right states (rho, u, p) of a gamma-law gas; the star region solved on construction."""

    def __init__(self, left, right, gamma=1.4, tol=1e-12, max_iter=100):
        self.gamma = g = float(gamma)
        if not g > 1.0:
            raise ValueError(f"gamma must exceed 1, got {gamma}")
        self.rho_l, self.u_l, self.p_l = map(float, left)
        self.rho_r, self.u_r, self.p_r = map(float, right)
        if min(self.rho_l, self.rho_r, self.p_l, self.p_r) <= 0:
            raise ValueError("densities and pressures must be positive")
        self.c_l = math.sqrt(g * self.p_l / self.rho_l)
        self.c_r = math.sqrt(g * self.p_r / self.rho_r)
        # pressure positivity condition (Toro 4.40): otherwise the two rarefactions leave a vacuum
        if 2.0 * (self.c_l + self.c_r) / (g - 1.0) <= self.u_r - self.u_l:
            raise ValueError("the initial states generate a vacuum")
        self.p_star, self.u_star, self.iterations = self._star(tol, max_iter)
        self.rho_star_l = self._rho_star(self.rho_l, self.p_l)
        self.rho_star_r = self._rho_star(self.rho_r, self.p_r)

    # ------------------------------------------------------------------ star region
    def _f(self, p, rho_k, p_k, c_k):
        """Toro 4.6/4.7: f_K(p) and its derivative, shock branch for p > p_K, rarefaction otherwise."""
        g = self.gamma
        if p > p_k:
            a = 2.0 / ((g + 1.0) * rho_k)
            b = (g - 1.0) / (g + 1.0) * p_k
            q = math.sqrt(a / (p + b))
            return (p - p_k) * q, q * (1.0 - 0.5 * (p - p_k) / (p + b))
        r = p / p_k
        f = 2.0 * c_k / (g - 1.0) * (r ** ((g - 1.0) / (2.0 * g)) - 1.0)
        df = 1.0 / (rho_k * c_k) * r ** (-(g + 1.0) / (2.0 * g))
        return f, df

    def _star(self, tol, max_iter):
        g = self.gamma
        du = self.u_r - self.u_l
        z = (g - 1.0) / (2.0 * g)
        # two-rarefaction approximation (Toro 4.46) as the initial guess
        p = ((self.c_l + self.c_r - 0.5 * (g - 1.0) * du) / (self.c_l / self.p_l ** z + self.c_r / self.p_r ** z)) ** (1.0 / z)
        p = max(p, tol)
        for it in range(1, max_iter + 1):
            fl, dfl = self._f(p, self.rho_l, self.p_l, self.c_l)
            fr, dfr = self._f(p, self.rho_r, self.p_r, self.c_r)
            p_new = p - (fl + fr + du) / (dfl + dfr)
            p_new = max(p_new, tol)
            change = 2.0 * abs(p_new - p) / (p_new + p)  # Toro 4.44
            p = p_new
            if change < tol:
                break
        else:
            raise RuntimeError(f"Newton iteration for p* did not converge in {max_iter} steps")
        fl, _ = self._f(p, self.rho_l, self.p_l, self.c_l)
        fr, _ = self._f(p, self.rho_r, self.p_r, self.c_r)
        u = 0.5 * (self.u_l + self.u_r) + 0.5 * (fr - fl)
        return p, u, it

    def _rho_star(self, rho_k, p_k):
        """Density behind the wave of side K: shock (Toro 4.50/4.57) or rarefaction (4.53/4.60)."""
        g, r = self.gamma, self.p_star / p_k
        if self.p_star > p_k:
            q = (g - 1.0) / (g + 1.0)
            return rho_k * (r + q) / (r * q + 1.0)
        return rho_k * r ** (1.0 / g)

    # ------------------------------------------------------------------ waves
    def waves(self):
        """Speeds of the waves: left head and tail (equal for a shock), contact, right tail and head."""
        g = self.gamma
        out = {"contact": self.u_star}
        for side, rho_k, u_k, p_k, c_k, s in (("left", self.rho_l, self.u_l, self.p_l, self.c_l, -1.0),
                                             ("right", self.rho_r, self.u_r, self.p_r, self.c_r, 1.0)):
            if self.p_star > p_k:
                speed = u_k + s * c_k * math.sqrt((g + 1.0) / (2.0 * g) * self.p_star / p_k + (g - 1.0) / (2.0 * g))
                out[f"{side}_shock"] = speed
            else:
                c_star = c_k * (self.p_star / p_k) ** ((g - 1.0) / (2.0 * g))
                out[f"{side}_head"] = u_k + s * c_k
                out[f"{side}_tail"] = self.u_star + s * c_star
        return out

    def sample(self, s):
        """(rho, u, p) at the similarity coordinate s = (x - x0) / t (array or scalar), Toro section 4.5."""
        s = np.asarray(s, dtype=float)
        g = self.gamma
        rho = np.empty_like(s)
        u = np.empty_like(s)
        p = np.empty_like(s)
        q = (g - 1.0) / (g + 1.0)
        for side, sign, rho_k, u_k, p_k, c_k, rho_sk in (
                ("left", -1.0, self.rho_l, self.u_l, self.p_l, self.c_l, self.rho_star_l),
                ("right", 1.0, self.rho_r, self.u_r, self.p_r, self.c_r, self.rho_star_r)):
            on_side = (s <= self.u_star) if sign < 0 else (s > self.u_star)
            # signed coordinate: positive away from the contact, so both sides share one formula
            if self.p_star > p_k:  # shock
                shock = u_k + sign * c_k * math.sqrt((g + 1.0) / (2.0 * g) * self.p_star / p_k + (g - 1.0) / (2.0 * g))
                ahead = on_side & (sign * (s - shock) >= 0)
                behind = on_side & ~ahead
                rho[ahead], u[ahead], p[ahead] = rho_k, u_k, p_k
                rho[behind], u[behind], p[behind] = rho_sk, self.u_star, self.p_star
            else:  # rarefaction
                c_star = c_k * (self.p_star / p_k) ** ((g - 1.0) / (2.0 * g))
                head, tail = u_k + sign * c_k, self.u_star + sign * c_star
                ahead = on_side & (sign * (s - head) >= 0)
                star = on_side & (sign * (s - tail) < 0)
                fan = on_side & ~ahead & ~star
                rho[ahead], u[ahead], p[ahead] = rho_k, u_k, p_k
                rho[star], u[star], p[star] = rho_sk, self.u_star, self.p_star
                sf = s[fan]
                # Toro 4.56 (left fan) and 4.63 (right fan)
                base = 2.0 / (g + 1.0) - sign * q / c_k * (u_k - sf)
                rho[fan] = rho_k * base ** (2.0 / (g - 1.0))
                u[fan] = 2.0 / (g + 1.0) * (-sign * c_k + 0.5 * (g - 1.0) * u_k + sf)
                p[fan] = p_k * base ** (2.0 * g / (g - 1.0))
        return rho, u, p

    def profile(self, x, t, x0=0.0):
        """(rho, u, p) at positions x and time t > 0 for the diaphragm at x0."""
        if t <= 0:
            raise ValueError("t must be positive")
        return self.sample((np.asarray(x, dtype=float) - x0) / t)


SOD = ((1.0, 0.0, 1.0), (0.125, 0.0, 0.1))


def main():
    rp = RiemannProblem(*SOD, gamma=1.4)
    print(f"Sod, gamma = 1.4: p* = {rp.p_star:.5f} (Toro 0.30313), u* = {rp.u_star:.5f} (Toro 0.92745), "
          f"rho*L = {rp.rho_star_l:.5f} (0.42632), rho*R = {rp.rho_star_r:.5f} (0.26557); {rp.iterations} Newton steps")
    for k, v in rp.waves().items():
        print(f"  {k:12s} speed {v:+.5f}, at t = 0.2 from x0 = 0.5: x = {0.5 + 0.2 * v:.5f}")


if __name__ == "__main__":
    main()
