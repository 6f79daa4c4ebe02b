"""The right-hand side: one fused, gather-form pair loop.

For particle a and its neighbours b within 2h (Monaghan 1992; Gomez-Gesteira
et al. 2012), the loop sums, in this order:

    continuity   d rho_a/dt = sum_b m_b u_ab . grad_a W_ab                      [kg/m^3/s]
                 + 2 delta h c0 sum_b (m_b/rho_b) psi_ab F_ab over fluid b (delta-SPH,
                 ``physics/diffusion.py``): psi_ab = rho_a - rho_b - (rho0/c0^2) g . r_ab
                 - (grad_a + grad_b) . r_ab / 2; ``ddt`` = 2 delta h c0 (0: off),
                 ``ddt_hydro`` = rho0/c0^2 or 0, ``grx, gry`` the renormalised gradient or 0;
                 with ``lag_grad`` the same pass sums this evaluation's gradient into
                 ``grx_new, gry_new`` for the next one (as the lagged SPS stress)
    momentum     d u_a/dt   = - sum_b m_b (P_a/rho_a^2 + P_b/rho_b^2 + Pi_ab) grad_a W_ab
                 (with ``use_kgc`` the pressure part's gradient corrected, ``physics/correction.py``)
    viscosity    Pi_ab: Monaghan artificial viscosity (``physics/viscosity.py``), or
                 the laminar term and the SPS stress divergence (``physics/sps.py``);
                 with SPS on, the same pass sums the velocity gradient of a and writes
                 the stress the next evaluation uses (``tau_new``; see ``physics/sps.py``)
    gravity      + g                                                          [m/s^2]
    XSPH         d r_a/dt = u_a + eps sum_b (m_b/rho_ab) (u_b - u_a) W_ab      [m/s]

Every term that is switched off (alpha = 0, eps = 0) is a loop-invariant
branch and costs nothing.  Boundary particles (kind != 0) get continuity only:
their acceleration is zero and their position rate is their own (prescribed)
velocity, as dynamic boundary particles (Dalrymple & Knio 2001; Crespo et al.
2007) require.

Gather form: each particle writes only its own entries, so the loop is
race-free under ``prange`` and bit-identical for any thread count.
``vsig[a] = max_b |mu_ab|`` feeds the viscous time-step criterion.
"""
import math

from wcsph.engine._jit import njit, prange
from wcsph.engine.kernels import kernel_wf
from wcsph.engine.neighbors import min_image
from wcsph.engine.physics.diffusion import solve_gradient
from wcsph.engine.physics.sps import tau
from wcsph.engine.physics.viscosity import monaghan_pi, mu_ab

FLUID = 0
WALL = 1
PADDLE = 2


@njit(parallel=True)
def rates(x, y, u, v, rho, pr2, c, m, kind, nbr, nn,
          h, kernel, alpha, eta2, eps, gx, gy, nu0, use_sps, cs_delta2, ci_delta2, txx, txy, tyy, period,
          ddt, ddt_hydro, grx, gry, lag_grad, use_kgc, lxx, lxy, lyy, ax, ay, drho, xu, xv, vsig, txx_new, txy_new, tyy_new, nu_t, grx_new, gry_new):
    """Rates of every particle; ``pr2 = p / rho^2`` comes from the EOS pass.

    With ``use_sps``: ``txx, txy, tyy`` are the carried tau / rho^2 it reads, and
    ``txx_new, txy_new, tyy_new, nu_t`` what it writes from this evaluation's
    velocity gradient (distinct arrays: the loop stays race-free).
    With ``use_kgc``: ``lxx, lxy, lyy`` are the gradient correction L of every particle
    (``physics/correction.py``), and the pressure term uses (L_a + L_b)/2 grad_a W_ab.
    """
    n = x.shape[0]
    support2 = 4.0 * h * h
    inv_h = 1.0 / h
    use_xsph = eps > 0.0
    use_lam = nu0 > 0.0
    use_ddt = ddt > 0.0
    hgx = ddt_hydro * gx
    hgy = ddt_hydro * gy
    for a in prange(n):
        xa = x[a]
        ya = y[a]
        ua = u[a]
        va = v[a]
        rhoa = rho[a]
        ca = c[a]
        pa_r2 = pr2[a]
        fluid = kind[a] == FLUID
        if use_sps:
            txa = txx[a]
            tya = txy[a]
            tza = tyy[a]
        mxx = 0.0
        mxy = 0.0
        myy = 0.0
        gsx = 0.0
        gsy = 0.0
        dudx = 0.0
        dudy = 0.0
        dvdx = 0.0
        dvdy = 0.0
        d_rho = 0.0
        fx = 0.0
        fy = 0.0
        sx = 0.0
        sy = 0.0
        mu_max = 0.0
        for k in range(nn[a]):
            b = nbr[a, k]
            dx = min_image(xa - x[b], period)
            dy = ya - y[b]
            r2 = dx * dx + dy * dy
            if r2 >= support2:
                continue
            q = math.sqrt(r2) * inv_h
            w, f = kernel_wf(kernel, q, h)      # W_ab and grad_a W_ab = f * r_ab
            dux = ua - u[b]
            duy = va - v[b]
            vdotr = dux * dx + duy * dy
            mb = m[b]
            # continuity
            d_rho += mb * vdotr * f
            # density diffusion, fluid pairs only (dynamic boundary densities are not hydrostatic)
            if use_ddt and fluid and kind[b] == FLUID:
                psi = (rhoa - rho[b] - (hgx * dx + hgy * dy)
                       - 0.5 * ((grx[a] + grx[b]) * dx + (gry[a] + gry[b]) * dy))
                d_rho += ddt * mb / rho[b] * psi * f
                if lag_grad:        # renormalised gradient moments, as physics/diffusion.py
                    vf = mb / rho[b] * f
                    mxx -= vf * dx * dx
                    mxy -= vf * dx * dy
                    myy -= vf * dy * dy
                    drb = rho[b] - rhoa
                    gsx += vf * drb * dx
                    gsy += vf * drb * dy
            if fluid:
                # pressure gradient
                coef = pa_r2 + pr2[b]
                # artificial viscosity: Pi_ab acts on approaching pairs (mu_ab < 0); written
                # with min() rather than a branch, which mispredicts half the time in a flow
                rb = rho[b]
                inv_r2e = 1.0 / (r2 + eta2)
                mu = mu_ab(h, vdotr, inv_r2e)           # shared with the laminar term
                mu_max = max(mu_max, abs(mu))
                inv_rho_ab = 2.0 / (rhoa + rb)
                pi_ab = monaghan_pi(alpha, min(mu, 0.0), ca, c[b], inv_rho_ab)
                if use_kgc:     # the pressure part's gradient corrected: L_ab r_ab in place of r_ab
                    cxx = 0.5 * (lxx[a] + lxx[b])
                    cxy = 0.5 * (lxy[a] + lxy[b])
                    cyy = 0.5 * (lyy[a] + lyy[b])
                    fx -= mb * (coef * (cxx * dx + cxy * dy) + pi_ab * dx) * f
                    fy -= mb * (coef * (cxy * dx + cyy * dy) + pi_ab * dy) * f
                else:
                    coef += pi_ab
                    fx -= mb * coef * f * dx
                    fy -= mb * coef * f * dy
                # laminar viscosity (Lo & Shao 2002): r_ab . grad W = f r^2
                if use_lam:
                    lam = 2.0 * nu0 * mb * f * r2 * inv_rho_ab * inv_r2e
                    fx += lam * dux
                    fy += lam * duy
                # SPS stress (Dalrymple & Rogers 2006): sum m_b (tau_a/rho_a^2 + tau_b/rho_b^2) . grad W
                if use_sps:
                    sxx = txa + txx[b]
                    sxy = tya + txy[b]
                    syy = tza + tyy[b]
                    fx += mb * f * (sxx * dx + sxy * dy)
                    fy += mb * f * (sxy * dx + syy * dy)
                    # velocity gradient of a: sum_b (m_b/rho_b) (u_b - u_a) (x) grad_a W_ab
                    vb = mb / rb * f
                    dudx -= vb * dux * dx
                    dudy -= vb * dux * dy
                    dvdx -= vb * duy * dx
                    dvdy -= vb * duy * dy
                # XSPH, over fluid neighbours
                if use_xsph and kind[b] == FLUID:
                    wx = mb * w * inv_rho_ab
                    sx -= wx * dux
                    sy -= wx * duy
        drho[a] = d_rho
        vsig[a] = mu_max
        if lag_grad:
            grx_new[a], gry_new[a] = solve_gradient(mxx, mxy, myy, gsx, gsy)
        if use_sps:
            if fluid:
                t_xx, t_xy, t_yy, nt = tau(dudx, dudy, dvdx, dvdy, cs_delta2, ci_delta2)
                inv_rho = 1.0 / rhoa                   # tau() gives tau / rho; carried: tau / rho^2
                txx_new[a] = t_xx * inv_rho
                txy_new[a] = t_xy * inv_rho
                tyy_new[a] = t_yy * inv_rho
                nu_t[a] = nt
            else:
                txx_new[a] = 0.0
                txy_new[a] = 0.0
                tyy_new[a] = 0.0
                nu_t[a] = 0.0
        if fluid:
            # gravity
            ax[a] = fx + gx
            ay[a] = fy + gy
            xu[a] = ua + eps * sx
            xv[a] = va + eps * sy
        else:
            ax[a] = 0.0
            ay[a] = 0.0
            xu[a] = ua
            xv[a] = va
