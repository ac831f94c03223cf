"""Pins the Stackelberg math of sppo_jax/stackelberg.py against dense linear algebra (docs/algorithm.md, the
leader's Stackelberg gradient and the leader's CG solve)."""

import functools

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from jax.flatten_util import ravel_pytree

from sppo_jax import losses
from sppo_jax import stackelberg as st


@pytest.fixture(autouse=True)
def x64():
    with jax.enable_x64(True):
        yield


# Test programs are tiny; XLA's backend optimisation would cost more than it saves on this shared CPU.
jit = functools.partial(jax.jit, compiler_options={"xla_backend_optimization_level": 0})


def dense(matvec, like):
    """The matrix of a linear map on pytrees shaped like `like`."""
    x, unravel = ravel_pytree(like)
    return jax.vmap(lambda e: ravel_pytree(matvec(unravel(e)))[0], out_axes=1)(jnp.eye(x.size))


def spd(seed, n, cond=50.0):
    q, _ = np.linalg.qr(np.random.default_rng(seed).normal(size=(n, n)))
    return (q * np.geomspace(1.0, cond, n)) @ q.T


# ---------------------------------------------------------------------------------------------------- CG
@jit
def cg(a, b, max_iters=20, rtol=1e-3, atol=1e-8):
    """CG on a dense matrix; everything traced, so one compile per shape."""
    return st.conjugate_gradient(lambda p: a @ p, b, max_iters, rtol, atol)


def test_cg_matches_solve_on_arrays_and_pytrees():
    rng = np.random.default_rng(0)
    # The reference's +1e-12 guards in α and β stall CG once ‖r‖ ~ 1e-6 (pᵀAp ~ 1e-12), whatever rtol says, so
    # tight comparisons use ‖b‖ ~ 1e3.
    a = spd(1, 7)
    b = 1e3 * rng.normal(size=7)
    x, info = cg(a, b, 50, 1e-9, 0.0)
    np.testing.assert_allclose(x, jnp.linalg.solve(a, b), rtol=1e-7)
    assert 7 <= int(info.iterations) <= 12 and float(info.residual) < 1e-9 and not info.stopped_on_curvature

    # pytree right-hand side: a dict of two arrays of different shapes, A acting on the flattened vector
    b_tree = {"u": 1e3 * jnp.asarray(rng.normal(size=3)), "w": 1e3 * jnp.arange(4.0).reshape(2, 2)}
    flat, unravel = ravel_pytree(b_tree)
    x_tree, _ = st.conjugate_gradient(lambda p: unravel(a @ ravel_pytree(p)[0]), b_tree, 50, 1e-9, 0.0)
    np.testing.assert_allclose(ravel_pytree(x_tree)[0], jnp.linalg.solve(a, flat), rtol=1e-7)
    assert jax.tree.structure(x_tree) == jax.tree.structure(b_tree)


def test_cg_iteration_count_and_tolerances():
    # three distinct eigenvalues: exact CG converges in exactly three steps
    a = jnp.diag(jnp.array([1.0, 1.0, 4.0, 4.0, 9.0, 9.0]))
    b = jnp.ones(6)
    x, info = cg(a, b, 20, 1e-10)
    assert int(info.iterations) == 3
    np.testing.assert_allclose(x, b / jnp.diag(a), rtol=1e-10)

    a = spd(2, 12, cond=1e3)
    b = np.random.default_rng(3).normal(size=12)
    _, info = cg(a, b, 50, 1e-3)
    k = int(info.iterations)
    assert float(info.residual) < 1e-3
    _, before = cg(a, b, k - 1, 1e-3)  # one step less: not yet converged
    assert int(before.iterations) == k - 1 and float(before.residual) >= 1e-3
    _, capped = cg(a, b, 2, 1e-12)
    assert int(capped.iterations) == 2
    _, abs_stop = cg(a, b, 50, 0.0, 1e2 * float(jnp.linalg.norm(b)))
    assert int(abs_stop.iterations) == 1  # ‖r‖ < atol after the first step

    # vmapped over right-hand sides needing different iteration counts: each keeps its own iterates
    bs = jnp.stack([b, jnp.zeros(12), jnp.eye(12)[0] * 3.0])
    xs, infos = jax.vmap(cg, in_axes=(None, 0, None, None))(a, bs, 50, 1e-6)
    assert len(set(np.asarray(infos.iterations).tolist())) >= 2
    for i in range(3):
        xi, ii = cg(a, bs[i], 50, 1e-6)
        np.testing.assert_allclose(xs[i], xi, rtol=1e-7, atol=1e-10)
        assert int(infos.iterations[i]) == int(ii.iterations)


def test_cg_zero_rhs_and_indefinite_stop():
    x, info = cg(2.0 * jnp.eye(3), jnp.zeros(3))
    assert np.all(x == 0) and int(info.iterations) == 0 and float(info.residual) == 0.0
    assert not info.stopped_on_curvature

    # A = diag(2, 1, −1), b = 1: step 1 has pᵀAp = 2 > 0 (x₁ = 1.5 b), step 2 has pᵀAp = −22.5 → stop, keep x₁
    a = jnp.diag(jnp.array([2.0, 1.0, -1.0]))
    x, info = cg(a, jnp.ones(3), 20, 1e-10)
    assert int(info.iterations) == 1 and bool(info.stopped_on_curvature)
    np.testing.assert_allclose(x, 1.5 * jnp.ones(3))
    x, info = cg(-jnp.eye(3), jnp.ones(3))  # negative definite: stops at once, x = 0
    assert int(info.iterations) == 0 and bool(info.stopped_on_curvature) and np.all(x == 0)
    x, info = cg(jnp.nan * jnp.eye(3), jnp.ones(3))  # NaN curvature: stop, no NaN out
    assert np.all(jnp.isfinite(x)) and bool(info.stopped_on_curvature)


# --------------------------------------------------------------------------- Fisher-vector products (§7.4)
def mlp_policy(seed, d=3, h=4, a=1, s=3, n=4):
    """Tiny per-node MLP Gaussian policy over [s, n] nodes; the last node of every other state is padding."""
    rng = np.random.default_rng(seed)
    theta = {
        "w1": rng.normal(size=(d, h)),
        "b1": 0.1 * rng.normal(size=h),
        "w2": rng.normal(size=(h, a)),
        "b2": np.zeros(a),
        "log_std": np.full(a, -0.4),
    }
    theta = jax.tree.map(jnp.asarray, theta)
    obs = jnp.asarray(rng.normal(size=(s, n, d)))
    mask = np.ones((s, n), bool)
    mask[::2, -1] = False

    def dist_fn(th, obs=obs):
        mean = jnp.tanh(obs @ th["w1"] + th["b1"]) @ th["w2"] + th["b2"]
        return (mean[..., 0], th["log_std"][0], mask) if a == 1 else (mean, th["log_std"], mask)

    return theta, dist_fn, obs, mask


def self_kl_reference(dist_fn, theta0):
    """mean over real nodes of Σ_dims KL(N(μ, σ) ‖ N(μ₀, σ₀)), written out independently of the module."""
    mu0, ls0, mask = dist_fn(theta0)

    def kl(th):
        mu, ls, _ = dist_fn(th)
        ls, l0 = jnp.broadcast_to(ls, mu.shape), jnp.broadcast_to(ls0, mu.shape)
        per = jnp.log(jnp.exp(l0) / jnp.exp(ls)) + (jnp.exp(ls) ** 2 + (mu - mu0) ** 2) / (2 * jnp.exp(l0) ** 2) - 0.5
        per = per.reshape(mask.shape + (-1,)).sum(-1)
        return jnp.sum(jnp.where(mask, per, 0.0)) / jnp.sum(mask)

    return kl


@pytest.mark.parametrize("action_dim", [1, 2])
def test_fisher_vector_product_matches_hessian_of_self_kl(action_dim):
    theta, dist_fn, obs, mask = mlp_policy(3, a=action_dim)
    obs_pad = jnp.where(mask[..., None], obs, 100.0)  # padded nodes' features changed

    @jit
    def matrices(theta):
        x0, unravel = ravel_pytree(theta)
        hess = jax.hessian(lambda x: self_kl_reference(dist_fn, theta)(unravel(x)))(x0)
        gn = dense(st.fisher_vector_product(dist_fn, theta, "gauss_newton"), theta)
        h = dense(st.fisher_vector_product(dist_fn, theta, "hessian"), theta)
        pad = dense(st.fisher_vector_product(lambda th: dist_fn(th, obs_pad), theta), theta)
        return hess, gn, h, pad

    hess, f_gn, f_h, f_pad = matrices(theta)
    np.testing.assert_allclose(f_gn, hess, atol=1e-12)
    np.testing.assert_allclose(f_h, hess, atol=1e-12)
    # log-std block = 2 per action dim, no mean/log-std cross terms; PSD
    ls = np.asarray(ravel_pytree({**jax.tree.map(jnp.zeros_like, theta), "log_std": jnp.ones(action_dim)})[0]) > 0
    np.testing.assert_allclose(f_gn[np.ix_(ls, ls)], 2.0 * jnp.eye(action_dim), atol=1e-12)
    np.testing.assert_allclose(f_gn[np.ix_(ls, ~ls)], 0.0, atol=1e-12)
    assert float(jnp.linalg.eigvalsh(f_gn).min()) > -1e-12
    np.testing.assert_allclose(f_pad, f_gn, atol=1e-12)  # padded nodes never enter


# ----------------------------------------------------------------------- a tiny leader/follower problem
REAL = 3  # real episodes of the E = 4 in every test problem; the 4th is padding filled with nonsense


def make_problem(seed, e=4, t=6, m=6, n=3, d_l=3, k=3, d_f=3):
    """Linear-softmax leader (12 params) and per-node linear-Gaussian follower (5 params), as arrays."""
    rng = np.random.default_rng(seed)
    theta_L = {"w": 0.5 * rng.normal(size=(d_l, k)), "b": 0.1 * rng.normal(size=k)}
    theta_F = {"w": 0.5 * rng.normal(size=d_f), "b": np.array(0.1), "log_std": np.array(-0.3)}
    ep = np.arange(e) < REAL
    node_mask = np.ones((e, m, n), bool)
    node_mask[:, ::2, -1] = False  # every other state has a padded last node
    data = {
        "l_obs": rng.normal(size=(e, t, d_l)),
        "l_act": rng.integers(0, k, (e, t)),
        "f_obs": rng.normal(size=(e, m, n, d_f)),
        "f_act": rng.normal(size=(e, m, n)),
        "node_mask": node_mask & ep[:, None, None],
    }  # the Fisher sees real nodes of real episodes only
    perturb = lambda th, scale: jax.tree.map(lambda x: x + scale * rng.normal(size=np.shape(x)), th)
    old_l, old_f = _logps(perturb(theta_L, 0.1), perturb(theta_F, 0.03), data)  # some ratios leave [0.8, 1.2]
    garbage = lambda x: np.where(ep[:, None], x, 50.0)  # padding holds nonsense that must never matter
    batch = st.StackelbergBatch(
        leader_old_logp=garbage(old_l),
        leader_adv=rng.normal(size=(e, t)),
        leader_mask=np.broadcast_to(ep[:, None], (e, t)),
        follower_old_logp=garbage(old_f),
        follower_adv=rng.normal(size=(e, m)),
        follower_mask=np.broadcast_to(ep[:, None], (e, m)),
        episode_mask=ep,
    )
    return jax.tree.map(jnp.asarray, (theta_L, theta_F, batch, data))


@jit
def _logps(theta_L, theta_F, data):
    leader_logp, follower_logp, _ = closures(data)
    return leader_logp(theta_L), follower_logp(theta_F)


def closures(data):
    def leader_logp(th):
        logits = jax.nn.log_softmax(data["l_obs"] @ th["w"] + th["b"])
        return jnp.take_along_axis(logits, data["l_act"][..., None], -1)[..., 0]

    def follower_mean(th):
        return data["f_obs"] @ th["w"] + th["b"]

    def follower_logp(th):
        z = (data["f_act"] - follower_mean(th)) / jnp.exp(th["log_std"])
        per_node = -0.5 * z**2 - th["log_std"] - 0.5 * jnp.log(2 * jnp.pi)
        return jnp.sum(jnp.where(data["node_mask"], per_node, 0.0), -1)  # per state: sum over real nodes

    def follower_dist(th):
        e, m, n = data["node_mask"].shape
        return follower_mean(th).reshape(e * m, n), th["log_std"], data["node_mask"].reshape(e * m, n)

    return leader_logp, follower_logp, follower_dist


@functools.partial(jit, static_argnames="clip")
def reference(theta_L, theta_F, batch, data, clip):
    """Dense brute force on the real episodes only (sliced off, no masks): ∇ℓ_L, K = ∂²J_a/∂θF∂θL, F, v = ∇J_c."""
    leader_logp, follower_logp, follower_dist = closures(data)
    xl, unravel_l = ravel_pytree(theta_L)
    xf, unravel_f = ravel_pytree(theta_F)
    real = lambda a: a[:REAL]

    def ppo(logp, old, adv):
        r = jnp.exp(logp - old)
        obj = r * adv if clip is None else jnp.minimum(r * adv, jnp.clip(r, 1 - clip, 1 + clip) * adv)
        return -jnp.mean(obj)

    loss_l = lambda x: ppo(real(leader_logp(unravel_l(x))), real(batch.leader_old_logp), real(batch.leader_adv))
    loss_f = lambda x: ppo(real(follower_logp(unravel_f(x))), real(batch.follower_old_logp), real(batch.follower_adv))

    def j_a(x_l, x_f):
        lbar = jnp.mean(jnp.exp(real(leader_logp(unravel_l(x_l))) - real(batch.leader_old_logp)), 1)
        rho = jnp.exp(real(follower_logp(unravel_f(x_f))) - real(batch.follower_old_logp))
        return -jnp.mean(lbar * jnp.mean(rho * real(batch.follower_adv), 1))

    return {
        "g_surr": jax.grad(loss_l)(xl),
        "cross": jax.jacfwd(jax.grad(j_a, argnums=1), argnums=0)(xl, xf),
        "fisher": jax.hessian(lambda x: self_kl_reference(follower_dist, theta_F)(unravel_f(x)))(xf),
        "v": jax.grad(loss_f)(xf),
        "hess_loss_f": jax.hessian(loss_f)(xf),
        "loss_l": loss_l(xl),
        "loss_f": loss_f(xf),
    }


def dense_step(ref, damping):
    """g_δ = Kᵀ (F + λI)⁻¹ v and g = ∇ℓ_L − g_δ by a dense solve."""
    ref = jax.tree.map(np.asarray, ref)
    s = np.linalg.solve(ref["fisher"] + damping * np.eye(ref["v"].size), ref["v"])
    g_delta = ref["cross"].T @ s
    return ref["g_surr"] - g_delta, g_delta


def run(
    theta_L,
    theta_F,
    batch,
    data,
    damping,
    gradient_ratio_limit=-1.0,
    s_gradient_limit=-1.0,
    clip=0.2,
    curvature="fisher",
    fvp_form="gauss_newton",
    cross_form="jvp",
    cg_rtol=1e-10,
):
    """implicit_leader_gradient on a test problem; damping, limits and rtol traced (one compile per config)."""
    return _run(
        theta_L,
        theta_F,
        batch,
        data,
        damping,
        gradient_ratio_limit,
        s_gradient_limit,
        cg_rtol,
        clip=clip,
        curvature=curvature,
        fvp_form=fvp_form,
        cross_form=cross_form,
    )


@functools.partial(jit, static_argnames=("clip", "curvature", "fvp_form", "cross_form"))
def _run(
    theta_L,
    theta_F,
    batch,
    data,
    damping,
    gradient_ratio_limit,
    s_gradient_limit,
    cg_rtol,
    *,
    clip,
    curvature,
    fvp_form,
    cross_form,
):
    leader_logp, follower_logp, follower_dist = closures(data)
    return st.implicit_leader_gradient(
        theta_L,
        theta_F,
        batch,
        leader_logp,
        follower_logp,
        follower_dist,
        clip=clip,
        damping=damping,
        gradient_ratio_limit=gradient_ratio_limit,
        s_gradient_limit=s_gradient_limit,
        curvature=curvature,
        fvp_form=fvp_form,
        cross_form=cross_form,
        cg_max_iters=40,
        cg_rtol=cg_rtol,
        cg_atol=0.0,
    )


flat = lambda tree: ravel_pytree(tree)[0]
finite = lambda tree: all(bool(jnp.all(jnp.isfinite(x))) for x in jax.tree.leaves(tree))


@pytest.mark.parametrize("clip", [0.2, None])
def test_implicit_gradient_matches_dense_bruteforce(clip):
    theta_L, theta_F, batch, data = problem = make_problem(4)
    ref = reference(*problem, clip=clip)
    want, g_delta = dense_step(ref, 0.5)
    g, met = run(*problem, 0.5, clip=clip)
    # the reference CG's +1e-12 guards stall it near ‖r‖ ~ 1e-8 here, hence 1e-7 ...
    np.testing.assert_allclose(flat(g), want, rtol=1e-7, atol=1e-10)
    np.testing.assert_allclose(met["g_delta_norm"], jnp.linalg.norm(g_delta), rtol=1e-7)
    np.testing.assert_allclose(met["g_surr_norm"], jnp.linalg.norm(ref["g_surr"]), rtol=1e-12)
    np.testing.assert_allclose(met["leader_loss"], ref["loss_l"], rtol=1e-12)
    np.testing.assert_allclose(met["follower_loss"], ref["loss_f"], rtol=1e-12)
    assert finite(met)
    # ... and with B̂ × 1e3 (PPO clipping is invariant to a positive scale; v, s, g_δ scale by 1e3) it is exact
    big = (theta_L, theta_F, batch._replace(follower_adv=1e3 * batch.follower_adv), data)
    want_big, _ = dense_step(reference(*big, clip=clip), 0.5)
    np.testing.assert_allclose(flat(run(*big, 0.5, clip=clip)[0]), want_big, rtol=1e-11)
    if clip is None:
        return
    # Hessian-form FVP and the §7.5 double-backward cross term give the same step
    g_h, _ = run(*problem, 0.5, clip=clip, fvp_form="hessian")
    g_db, _ = run(*problem, 0.5, clip=clip, cross_form="double_backward")
    np.testing.assert_allclose(flat(g_h), flat(g), rtol=1e-10, atol=1e-13)
    np.testing.assert_allclose(flat(g_db), flat(g), rtol=1e-10, atol=1e-13)


def test_clip_none_removes_clipping():
    problem = make_problem(4)
    _, met = run(*problem, 0.5)
    assert float(met["leader_clip_frac"]) > 0 and float(met["follower_clip_frac"]) > 0  # ratios leave the band
    g_c, _ = run(*problem, jnp.inf)
    g_n, met_n = run(*problem, jnp.inf, clip=None)
    assert float(jnp.linalg.norm(flat(g_c) - flat(g_n))) > 1e-3 * float(jnp.linalg.norm(flat(g_n)))
    np.testing.assert_allclose(flat(g_n), reference(*problem, clip=None)["g_surr"], rtol=1e-10)
    assert float(met_n["leader_clip_frac"]) == 0.0


def test_damping_limits_and_decoupled_ppo():
    theta_L, theta_F, batch, data = problem = make_problem(5)
    ref = reference(*problem, clip=0.2)
    leader_logp, follower_logp, _ = closures(data)
    # λ = inf (a Python float): CG skipped — no follower_dist needed at all — and g = g_surr
    decoupled = jit(lambda *p: st.implicit_leader_gradient(*p, leader_logp, follower_logp, None, damping=float("inf")))
    g_inf, met = decoupled(theta_L, theta_F, batch)
    np.testing.assert_allclose(flat(g_inf), ref["g_surr"], rtol=1e-12)
    assert int(met["cg_iterations"]) == 0 and float(met["g_delta_norm_raw"]) == 0.0
    # a traced λ = inf (e.g. a vmapped hyper-parameter grid) gives the same, without NaN
    g_tr, met_tr = run(*problem, jnp.inf)
    np.testing.assert_allclose(flat(g_tr), flat(g_inf), rtol=1e-13)
    assert int(met_tr["cg_iterations"]) == 0 and float(met_tr["g_delta_norm_raw"]) == 0.0 and finite(met_tr)
    # λ → ∞: g_δ shrinks like 1/λ and g → g_surr
    _, m7 = run(*problem, 1e7)
    g8, m8 = run(*problem, 1e8)
    np.testing.assert_allclose(1e8 * m8["g_delta_norm_raw"], 1e7 * m7["g_delta_norm_raw"], rtol=1e-5)
    np.testing.assert_allclose(flat(g8), ref["g_surr"], rtol=1e-6)
    # λ = 0 (undamped) is allowed and matches the dense undamped solve
    g0, _ = run(*problem, 0.0)
    np.testing.assert_allclose(flat(g0), dense_step(ref, 0.0)[0], rtol=1e-7, atol=1e-9)


def test_ratio_cap_and_element_clamp():
    problem = make_problem(5)
    g_surr = reference(*problem, clip=0.2)["g_surr"]
    g_raw, m_raw = run(*problem, 0.01)
    g_delta_raw = g_surr - flat(g_raw)
    assert float(m_raw["g_delta_norm_raw"]) > 1.5 * float(m_raw["g_surr_norm"])  # the cap has work to do
    for limit in (1.0, 0.5):
        g, m = run(*problem, 0.01, gradient_ratio_limit=limit)
        g_delta = g_surr - flat(g)
        assert float(jnp.linalg.norm(g_delta)) <= limit * float(jnp.linalg.norm(g_surr)) * (1 + 1e-9)
        np.testing.assert_allclose(g_delta, float(m["delta_scale"]) * g_delta_raw, rtol=1e-9, atol=1e-13)
        np.testing.assert_allclose(
            m["cos_surr_delta"],
            g_surr @ g_delta_raw / (jnp.linalg.norm(g_surr) * jnp.linalg.norm(g_delta_raw)),
            rtol=1e-9,
        )
    lim = 0.3 * float(jnp.max(jnp.abs(g_delta_raw)))
    g, _ = run(*problem, 0.01, s_gradient_limit=lim)
    np.testing.assert_allclose(g_surr - flat(g), jnp.clip(g_delta_raw, -lim, lim), rtol=1e-9, atol=1e-13)


def test_curvature_modes_and_analytic_indefinite():
    theta_L, theta_F, batch, data = problem = make_problem(7)
    ref = reference(*problem, clip=0.2)

    @jit
    def operators(theta_F, batch, data):
        _, follower_logp, follower_dist = closures(data)
        loss_f = lambda th: losses.clipped_surrogate(
            follower_logp(th), batch.follower_old_logp, batch.follower_adv, batch.follower_mask, 0.2
        )
        return [
            dense(st.curvature_operator(mode, theta_F, follower_dist, loss_f), theta_F)
            for mode in ("analytic", "fisher_correct")
        ]

    analytic, fisher_correct = operators(theta_F, batch, data)
    np.testing.assert_allclose(analytic, ref["hess_loss_f"], atol=1e-11)
    np.testing.assert_allclose(fisher_correct, ref["fisher"] - ref["hess_loss_f"], atol=1e-11)
    assert float(jnp.linalg.eigvalsh(ref["hess_loss_f"]).min()) < 0  # the raw Hessian is indefinite here

    # Without clipping J_c is linear in B̂, so ±B̂ flips the sign of vᵀHv: with vᵀHv > 0 CG runs on the indefinite
    # system, with vᵀHv < 0 it must stop at once (s = 0, g = g_surr). Never a NaN.
    ref_n = reference(*problem, clip=None)
    sign = 1.0 if float(ref_n["v"] @ ref_n["hess_loss_f"] @ ref_n["v"]) < 0 else -1.0
    for flip in (-sign, sign):
        b = batch._replace(follower_adv=flip * batch.follower_adv)
        g, met = run(theta_L, theta_F, b, data, 0.0, clip=None, curvature="analytic", cg_rtol=1e-3)
        assert finite((g, met))
    assert bool(met["cg_stopped_on_curvature"]) and int(met["cg_iterations"]) == 0
    np.testing.assert_allclose(flat(g), ref_n["g_surr"], rtol=1e-12)


def test_jit_vmap_over_seeds_and_float32():
    problems = [make_problem(10 + i) for i in range(3)]
    stacked = jax.tree.map(lambda *x: jnp.stack(x), *problems)
    gs, ms = jax.vmap(lambda *p: run(*p, 5.0, 1.0, cg_rtol=1e-3))(*stacked)
    for i, p in enumerate(problems):
        g, m = run(*p, 5.0, 1.0, cg_rtol=1e-3)
        np.testing.assert_allclose(flat(jax.tree.map(lambda x: x[i], gs)), flat(g), rtol=1e-10, atol=1e-13)
        assert int(ms["cg_iterations"][i]) == int(m["cg_iterations"])
    with jax.enable_x64(False):
        to32 = {jnp.dtype("float64"): jnp.float32, jnp.dtype("int64"): jnp.int32}
        p32 = jax.tree.map(lambda x: np.asarray(x).astype(to32.get(x.dtype, x.dtype)), problems[0])
        g32, m32 = run(*p32, 5.0, 1.0, cg_rtol=1e-3)
        assert flat(g32).dtype == jnp.float32 and finite(m32)
    np.testing.assert_allclose(flat(g32), flat(run(*problems[0], 5.0, 1.0, cg_rtol=1e-3)[0]), rtol=2e-3, atol=1e-5)


# ------------------------------------------------------------- a quadratic Stackelberg game with a known answer
def test_quadratic_game_stackelberg_equilibrium():
    """Follower f(x, y) = −½yᵀQy + yᵀBx (best response y*(x) = Q⁻¹Bx); leader g(x, y) = −½‖x − c‖² + dᵀy.

    In loss form ℓ_F = −f, ℓ_L = −g the total derivative is dℓ_L/dx = (x − c) − BᵀQ⁻¹d, so the Stackelberg
    equilibrium is x* = c + BᵀQ⁻¹d; gradient play (∂ℓ_L/∂x only) settles at x = c instead.
    """
    rng = np.random.default_rng(8)
    q = jnp.asarray(spd(8, 3, cond=4.0) + np.eye(3))
    bmat, c, d = (jnp.asarray(rng.normal(size=shape)) for shape in ((3, 2), (2,), (3,)))
    loss_f = lambda x, y: 0.5 * y @ q @ y - y @ bmat @ x
    loss_l = lambda x, y: 0.5 * jnp.sum((x - c) ** 2) - d @ y

    def leader_direction(x, y, damping):
        cross_vjp = lambda s: jax.grad(lambda xx: st.tree_vdot(jax.grad(loss_f, 1)(xx, y), s))(x)
        curv = st.hessian_vector_product(lambda yy: loss_f(x, yy), y)  # exact IFT: H = ∇²_y ℓ_F
        g_delta, _, _ = st.implicit_correction(cross_vjp, curv, jax.grad(loss_l, 1)(x, y), damping, 10, 1e-12)
        return jax.grad(loss_l, 0)(x, y) - g_delta

    x0, y0 = jnp.array([0.7, -0.4]), jnp.zeros(3)
    analytic = (x0 - c) - bmat.T @ jnp.linalg.solve(q, d)
    direction = jit(leader_direction)
    np.testing.assert_allclose(direction(x0, y0, 0.0), analytic, rtol=1e-8)
    np.testing.assert_allclose(direction(x0, y0, jnp.inf), x0 - c, rtol=1e-12)  # gradient play: ∂ℓ_L/∂x only
    assert float(jnp.linalg.norm(direction(x0, y0, jnp.inf) - analytic)) > 1e-2

    def play(damping):
        def step(xy, _):
            x, y = xy
            return (x - 0.1 * leader_direction(x, y, damping), y - 0.1 * jax.grad(loss_f, 1)(x, y)), None

        return jax.lax.scan(step, (x0, y0), length=600)[0]

    x_star = c + bmat.T @ jnp.linalg.solve(q, d)
    x_s, y_s = jit(play)(0.0)
    x_g, y_g = jit(play)(jnp.inf)
    np.testing.assert_allclose(x_s, x_star, atol=1e-8)
    np.testing.assert_allclose(y_s, jnp.linalg.solve(q, bmat @ x_star), atol=1e-8)
    np.testing.assert_allclose(x_g, c, atol=1e-8)
    np.testing.assert_allclose(y_g, jnp.linalg.solve(q, bmat @ c), atol=1e-8)
    value = lambda x: -loss_l(x, jnp.linalg.solve(q, bmat @ x))  # the leader's Stackelberg objective
    assert float(value(x_s)) > float(value(x_g)) + 1e-3


def test_ratio_is_exp_below_the_limit_and_never_overflows_float32():
    """r = exp(log r) up to log r = 20, then linear in log r with slope e^20: a design log-ratio of 150 (a policy
    far from its behaviour policy) gives a finite clipped loss and gradient in float32 instead of inf/NaN."""
    x = jnp.asarray([-30.0, -1.0, 0.0, 0.5, 19.0, 20.0, 21.0, 150.0], jnp.float32)
    mask = jnp.ones_like(x)
    r = losses.ratio(x, jnp.zeros_like(x), mask)
    np.testing.assert_allclose(np.asarray(r[:6]), np.exp(np.asarray(x[:6], np.float64)), rtol=2e-6)
    e20 = np.exp(20.0)
    np.testing.assert_allclose(np.asarray(r[6:]), e20 * (1.0 + np.asarray(x[6:]) - 20.0), rtol=2e-6)
    slope = jax.vmap(jax.grad(lambda v: losses.ratio(v, 0.0, 1.0)))(x)
    np.testing.assert_allclose(np.asarray(slope[:5]), np.exp(np.asarray(x[:5], np.float64)), rtol=2e-6)
    np.testing.assert_allclose(np.asarray(slope[6:]), e20, rtol=2e-6)
    assert np.isinf(np.exp(np.float32(150.0)))  # what a plain exp would give
    adv = jnp.asarray([1.0, -1.0, 0.5, -0.5, 1.0, -1.0, 1.0, -2.0], jnp.float32)
    loss, g = jax.value_and_grad(lambda lp: losses.clipped_surrogate(lp, jnp.zeros_like(lp), adv, mask, 0.2))(x)
    assert np.isfinite(float(loss)) and np.all(np.isfinite(np.asarray(g)))
    assert float(g[-1]) > 0  # the negative-advantage sample still pushes its log-prob down (loss ascends in it)
    assert float(jnp.sum(jnp.abs(losses.ratio(x, x + 1.0, jnp.zeros_like(x)) - 1.0))) == 0.0  # padding: ratio 1


# ------------------------------------------------------ one shared follower linearisation; cheaper CG, same solution
def logp_of_dist(data):
    """The test follower's per-state log-probs from its distribution outputs (mean [E·m, n], log_std broadcast)."""

    def fn(mean, log_std):
        e, m, n = data["node_mask"].shape
        z = (data["f_act"] - mean.reshape(e, m, n)) / jnp.exp(log_std.reshape(e, m, n))
        per_node = -0.5 * z**2 - log_std.reshape(e, m, n) - 0.5 * jnp.log(2 * jnp.pi)
        return jnp.sum(jnp.where(data["node_mask"], per_node, 0.0), -1)

    return fn


@functools.partial(jit, static_argnames=("shared", "preconditioner"))
def _leader_step(theta_L, theta_F, batch, data, x0=None, *, shared, preconditioner=None, rtol=1e-3):
    leader_logp, follower_logp, follower_dist = closures(data)
    return st.implicit_leader_gradient(
        theta_L,
        theta_F,
        batch,
        leader_logp,
        follower_logp,
        follower_dist,
        damping=0.5,
        gradient_ratio_limit=-1.0,
        cg_max_iters=40,
        cg_rtol=rtol,
        cg_atol=0.0,
        follower_logp_of_dist=logp_of_dist(data) if shared else None,
        cg_x0=x0,
        cg_preconditioner=preconditioner,
        return_solution=True,
    )


@pytest.mark.parametrize("seed", [4, 7])
def test_shared_follower_linearisation_equals_two_linearisations(seed):
    """v, the cross term and the Fisher from one linearisation of (mean, log_std): the leader gradient, s and every
    metric equal the path that linearises the log-probs and the distribution separately, to float rounding."""
    problem = make_problem(seed)
    g, met, s = _leader_step(*problem, shared=False)
    g_sh, met_sh, s_sh = _leader_step(*problem, shared=True)
    np.testing.assert_allclose(flat(g_sh), flat(g), rtol=1e-10, atol=1e-14)
    np.testing.assert_allclose(flat(s_sh), flat(s), rtol=1e-10, atol=1e-14)
    assert set(met_sh) == set(met) and int(met["cg_iterations"]) >= 2
    for k in met:
        np.testing.assert_allclose(met_sh[k], met[k], rtol=1e-10, atol=1e-14, err_msg=k)
    lin = st.shared_follower_linearisation(closures(problem[3])[2], logp_of_dist(problem[3]), problem[1])
    fisher = dense(st.fisher_vector_product(closures(problem[3])[2], problem[1]), problem[1])
    np.testing.assert_allclose(dense(lin.fvp, problem[1]), fisher, atol=1e-12)


def test_cg_warm_start_from_zero_is_the_reference_and_from_the_solution_stops():
    a, b = spd(2, 12, cond=1e3), np.random.default_rng(3).normal(size=12)
    x, info = cg(a, b, 50, 1e-6)
    x_0, info_0 = jit(lambda a, b: st.conjugate_gradient(lambda p: a @ p, b, 50, 1e-6, 1e-8, jnp.zeros(12)))(a, b)
    np.testing.assert_array_equal(x_0, x)
    assert int(info_0.iterations) == int(info.iterations) and float(info_0.residual) == float(info.residual)
    exact = np.linalg.solve(a, b)
    x_w, info_w = jit(lambda a, b, x0: st.conjugate_gradient(lambda p: a @ p, b, 50, 1e-6, 1e-8, x0))(a, b, exact)
    assert int(info_w.iterations) <= 1 and float(info_w.residual) < 1e-6
    np.testing.assert_allclose(x_w, exact, rtol=1e-9)
    # a nearby start: the same stopping rule, on b − A x of the returned x
    near = exact + 1e-3 * np.random.default_rng(4).normal(size=12)
    x_n, info_n = jit(lambda a, b, x0: st.conjugate_gradient(lambda p: a @ p, b, 50, 1e-6, 1e-8, x0))(a, b, near)
    assert 1 <= int(info_n.iterations) < 50 and float(info_n.residual) < 1e-6
    # a poor guess is scaled to its best multiple: never a worse start (A-norm error) than x₀ = 0
    bad = 100.0 * np.random.default_rng(5).normal(size=12)
    x_b, info_b = jit(lambda a, b, x0: st.conjugate_gradient(lambda p: a @ p, b, 0, 1e-6, 1e-8, x0))(a, b, bad)
    a_norm = lambda e: float(np.sqrt(e @ a @ e))  # noqa: E731
    assert int(info_b.iterations) == 0 and a_norm(x_b - exact) <= a_norm(exact)
    np.testing.assert_allclose(x_b, (bad @ b) / (bad @ a @ bad) * bad, rtol=1e-12)
    np.testing.assert_allclose(float(info_n.residual), np.linalg.norm(b - a @ x_n) / np.linalg.norm(b), rtol=1e-4)


def test_jacobi_preconditioned_cg_reaches_the_same_solution():
    """On an SPD matrix with a badly scaled diagonal, Jacobi PCG stops on the same rule ‖b − A x‖/‖b‖ < rtol in
    fewer steps; Hutchinson's diagonal is exact for a diagonal matrix and unbiased otherwise."""
    rng = np.random.default_rng(5)
    scale = np.geomspace(1e-2, 1e2, 16)
    a = jnp.asarray(scale[:, None] * spd(6, 16, cond=10.0) * scale[None, :])
    b = jnp.asarray(1e3 * rng.normal(size=16))  # ‖b‖ ≫ 1: the +1e-12 guards stay negligible (see above)

    @jit
    def solves(a, b):
        inv_d = st.jacobi_inverse_diagonal(lambda p: a @ p, b, 0.0, probes=4)
        pcg = st.conjugate_gradient(lambda p: a @ p, b, 200, 1e-7, 0.0, inv_diag=1.0 / jnp.diag(a))
        hutch = st.conjugate_gradient(lambda p: a @ p, b, 200, 1e-7, 0.0, inv_diag=inv_d)
        return st.conjugate_gradient(lambda p: a @ p, b, 200, 1e-7, 0.0), pcg, hutch, inv_d

    (x, info), (x_p, info_p), (x_h, info_h), inv_d = solves(a, b)
    exact = np.linalg.solve(a, b)
    for xi, ii in ((x_p, info_p), (x_h, info_h)):
        assert float(ii.residual) < 1e-7 and not ii.stopped_on_curvature
        assert np.linalg.norm(b - a @ xi) / np.linalg.norm(b) < 1e-7  # the rule holds for the true residual
        np.testing.assert_allclose(xi, exact, rtol=1e-5, atol=1e-7 * np.abs(exact).max())
    assert int(info_p.iterations) < int(info.iterations) // 2, (int(info_p.iterations), int(info.iterations))
    d = jnp.asarray(rng.uniform(0.5, 3.0, 9))
    np.testing.assert_allclose(st.jacobi_inverse_diagonal(lambda p: d * p, d, 2.0, probes=3), 1.0 / (d + 2.0))
    a1 = jnp.asarray(spd(6, 16, cond=10.0))  # unbiased: its error is the off-diagonal mass / √probes
    many = st.jacobi_inverse_diagonal(lambda p: a1 @ p, b, 0.0, probes=20000, key=jax.random.PRNGKey(1))
    np.testing.assert_allclose(1.0 / many, jnp.diag(a1), atol=0.05 * float(jnp.max(jnp.diag(a1))))
    assert bool(jnp.all(inv_d > 0))


def test_leader_gradient_with_warm_start_and_jacobi_matches_dense():
    """The options change how CG gets to s, not s: the leader gradient matches the dense solve at a tight rtol."""
    problem = make_problem(4)
    want, _ = dense_step(reference(*problem, clip=0.2), 0.5)
    _, _, s_ref = _leader_step(*problem, shared=True, rtol=1e-10)
    near = jax.tree.map(lambda x: 0.9 * x, s_ref)
    for x0, pre in ((near, None), (None, "jacobi"), (near, "jacobi")):
        g, met, _ = _leader_step(*problem, x0, shared=True, preconditioner=pre, rtol=1e-10)
        np.testing.assert_allclose(flat(g), want, rtol=1e-7, atol=1e-10)
        assert float(met["cg_residual"]) < 1e-6  # the +1e-12 guards stall near 1e-8 here (see above)
    _, met_w, _ = _leader_step(*problem, s_ref, shared=True, rtol=1e-3)
    assert int(met_w["cg_iterations"]) == 0
