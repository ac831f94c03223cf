"""The Stackelberg leader gradient: CG, Fisher-vector products and the implicit term (docs/algorithm.md, the clipped
surrogates).

Everything works on pytrees of parameters and on closures; nothing here knows about networks or envs. Conventions
follow the reference code (docs/algorithm.md, where the paper and the reference code disagree): every surrogate is a
LOSS (negated objective), the curvature operator A = H + λI stands in for the Hessian of the follower's loss, and the
leader descends

    g = ∇_θL ℓ_L − α · ∇²_{θL θF} J_a · (H + λI)⁻¹ ∇_θF J_c        (paper Eq. final surrogate, loss form),

i.e. the implicit-function-theorem total derivative of the leader loss when H = ∇²_θF(follower loss), λ = 0.
Layers: `conjugate_gradient` (any pytree), `curvature_operator` (u ↦ H u, linearised once), `implicit_correction`
(generic: s = (H + λI)⁻¹ v, g_δ = K s from closures), `implicit_leader_gradient` (the PPO surrogates of
docs/algorithm.md, the clipped surrogates on top). Global-norm clipping (40) and the Adam step are the caller's.

Curvature modes (the paper's Hessian ablation, docs/algorithm.md, the leader's CG solve; where the paper and the
reference code disagree); `implicit_correction` adds the λI:
- "fisher" (default): H = ∇²_θF mean_real_nodes KL(π_θF ‖ stopgrad π_θF) = the Fisher at the current θ_F.
- "fisher_correct": the reference's `fisher_correct=True`, which differentiates φ = KL − J_c with J_c the clipped
  follower LOSS: H = F − ∇²J_c = F + ∇²(follower objective).
- "analytic": H = ∇²J_c, the Hessian of the follower's clipped PPO loss itself (paper Prop. "second derivative";
  same sign as the Fisher it replaces). Indefinite in general: CG then stops on pᵀAp ≤ 0 and keeps its iterate.
"""

from __future__ import annotations

import math
import numbers
from typing import Any, Callable, NamedTuple

import jax
import jax.numpy as jnp
from jax.flatten_util import ravel_pytree

from sppo_jax.losses import clipped_surrogate, masked_mean, ratio, ratio_metrics, tree_where

Params = Any  # a pytree of arrays
Matvec = Callable[[Params], Params]

CURVATURES = ("fisher", "fisher_correct", "analytic")


# ------------------------------------------------------------------------------------------- pytree helpers
def tree_vdot(a: Params, b: Params) -> jax.Array:
    """⟨a, b⟩ over all leaves (one dot product of the flattened pytrees)."""
    return jnp.vdot(ravel_pytree(a)[0], ravel_pytree(b)[0])


def tree_norm(a: Params) -> jax.Array:
    """Euclidean norm of the flattened pytree."""
    return jnp.sqrt(tree_vdot(a, a))


def _axpy(alpha, x: Params, y: Params) -> Params:
    return jax.tree.map(lambda xi, yi: alpha * xi + yi, x, y)


# ------------------------------------------------------------------------ CG (docs/algorithm.md, the leader's CG solve)
class CGInfo(NamedTuple):
    iterations: jax.Array  # int32: CG steps applied to x
    residual: jax.Array  # final ‖r‖ / (‖b‖ + 1e-12)
    stopped_on_curvature: jax.Array  # bool: stopped because pᵀAp ≤ 0 (or non-finite) with r ≠ 0


def _converged(r_norm, b_norm, rtol, atol):
    """The reference's stopping rule on the residual r = b − A x: ‖r‖/(‖b‖ + 1e-12) < rtol or ‖r‖ < atol."""
    return (r_norm / (b_norm + 1e-12) < rtol) | (r_norm < atol)


def conjugate_gradient(
    matvec: Matvec,
    b: Params,
    max_iters: int = 20,
    rtol: float = 1e-3,
    atol: float = 1e-8,
    x0: Params | None = None,
    inv_diag: Params | None = None,
):
    """Solve A x = b for a pytree b, exactly the reference CG (docs/algorithm.md, the leader's CG solve). Returns (x,
    CGInfo).

    x₀ = 0, r₀ = p₀ = b; per step: Ap; stop (keeping x) if pᵀAp ≤ 0; α = rᵀr/(pᵀAp + 1e-12); x += αp; r −= αAp;
    stop if ‖r‖/(‖b‖ + 1e-12) < rtol or ‖r‖ < atol; β = r'ᵀr'/(rᵀr + 1e-12); stop if β is not finite; p = r + βp.
    A `lax.while_loop` with an `active` flag: it exits early when unbatched; under `vmap` JAX keeps stepping until
    every member has stopped and freezes the finished ones, so each member gets exactly its own iterates.
    max_iters/rtol/atol may be traced. Not reverse-differentiable (nothing needs to: the solution is detached).
    b = 0 gives x = 0 after 0 steps (pᵀAp = 0, not counted as a curvature stop). A NaN pᵀAp also stops CG.
    Like the reference, the +1e-12 guards stall progress once pᵀAp ≲ 1e-12 (‖r‖ ≲ 1e-6 for unit-scale A): harmless at
    rtol = 1e-3 unless ‖b‖ itself is that small.

    Options that reach the same solution quality (the stopping rule stays on r = b − A x, relative to ‖b‖):
    `x0` starts from c x₀ with c = x₀ᵀb / (x₀ᵀA x₀ + 1e-12), the best multiple of x₀ in the A-norm (so no worse
    a start than 0 even when x₀ is a poor guess; r₀ = b − c A x₀, one more product; the rule is tested at the start
    too, so an exact x₀ takes 0 steps, and x₀ = 0 is the reference CG); `inv_diag`, a pytree like b, is M⁻¹ of a
    Jacobi preconditioner (preconditioned CG: z = M⁻¹r, p₀ = z₀, α = rᵀz/(pᵀAp + 1e-12), β = r'ᵀz'/(rᵀz + 1e-12),
    p = z + βp). Neither given: the reference CG, op for op.
    """
    # The iterates live in one flat vector (one fused kernel per dot product / axpy instead of one per parameter
    # array); only A's products see the pytree.
    b_flat, unravel = ravel_pytree(b)

    def flat_matvec(v):
        return ravel_pytree(matvec(unravel(v)))[0]

    def precond(r):
        return r if inv_diag is None else ravel_pytree(inv_diag)[0] * r

    b_norm = tree_norm(b_flat)
    x, r, active = jnp.zeros_like(b_flat), b_flat, jnp.array(True)
    if x0 is not None:  # x₀ scaled by the α that minimises the A-norm error along it: never worse than x₀ = 0
        x = ravel_pytree(x0)[0].astype(b_flat.dtype)
        ax = flat_matvec(x)
        scale = tree_vdot(x, b_flat) / (tree_vdot(x, ax) + 1e-12)
        x, r = scale * x, _axpy(-scale, ax, b_flat)
        active = ~_converged(tree_norm(r), b_norm, rtol, atol)
    z = precond(r)
    init = (jnp.zeros((), jnp.int32), x, r, z, tree_vdot(r, z), active, jnp.array(False))

    def cond(state):
        k, *_, active, _ = state
        return active & (k < max_iters)

    def body(state):
        k, x, r, p, rz, active, curv = state
        ap = flat_matvec(p)
        pap = tree_vdot(p, ap)
        ok = pap > 0  # False for NaN as well
        alpha = rz / (pap + 1e-12)
        x_new, r_new = _axpy(alpha, p, x), _axpy(-alpha, ap, r)
        rr_new = tree_vdot(r_new, r_new)
        converged = _converged(jnp.sqrt(rr_new), b_norm, rtol, atol)
        z_new = precond(r_new)
        rz_new = rr_new if inv_diag is None else tree_vdot(r_new, z_new)
        beta = rz_new / (rz + 1e-12)
        step = active & ok
        state_new = (
            k + step.astype(jnp.int32),
            *tree_where(step, (x_new, r_new, _axpy(beta, p, z_new), rz_new), (x, r, p, rz)),
        )
        curv = curv | (active & ~ok & (rz > 0))
        active = step & ~converged & jnp.isfinite(beta)
        return (*state_new, active, curv)

    k, x, r, _, _, _, curv = jax.lax.while_loop(cond, body, init)
    return unravel(x), CGInfo(k, tree_norm(r) / (b_norm + 1e-12), curv)


def jacobi_inverse_diagonal(matvec: Matvec, like: Params, damping, probes: int = 4, key=None) -> Params:
    """M⁻¹ = 1 / diag(H + λI) for `conjugate_gradient`'s `inv_diag`: diag(H) by Hutchinson's estimator
    mean_p z_p ⊙ H z_p over `probes` Rademacher vectors (one vmapped product), clamped at 0 (H is PSD in the Fisher
    modes) so every entry is ≥ λ. Any positive diagonal keeps CG's solution; only the iteration count depends on
    the estimate."""
    flat, unravel = ravel_pytree(like)
    key = jax.random.PRNGKey(0) if key is None else key
    z = jax.random.rademacher(key, (probes, flat.size), flat.dtype)
    hz = jax.vmap(lambda zi: ravel_pytree(matvec(unravel(zi)))[0])(z)
    diag = damping + jnp.maximum(jnp.mean(z * hz, axis=0), 0.0)
    return unravel(1.0 / jnp.maximum(diag, 1e-12))


# -------------------------------------------------------------------------------------------------- curvature operators
def hessian_vector_product(f: Callable[[Params], jax.Array], x: Params) -> Matvec:
    """u ↦ ∇²f(x) u as forward-over-reverse (jvp of grad), linearised once at x (Pearlmutter; paper §4.2)."""
    return jax.linearize(jax.grad(f), x)[1]


def gaussian_kl(mean, log_std, mean_ref, log_std_ref):
    """Element-wise KL(N(mean, e^log_std) ‖ N(mean_ref, e^log_std_ref))."""
    var, var_ref = jnp.exp(2.0 * log_std), jnp.exp(2.0 * log_std_ref)
    return log_std_ref - log_std + (var + (mean - mean_ref) ** 2) / (2.0 * var_ref) - 0.5


def _node_weights(mask, like):
    """Per-element weights of the mean over real nodes: mask/Σmask, broadcast over trailing action dims."""
    w = (mask > 0).astype(like.dtype) / jnp.maximum(jnp.sum(mask > 0), 1)
    return w.reshape(w.shape + (1,) * (like.ndim - w.ndim))


def fisher_vector_product(dist_fn: Callable, theta_F: Params, form: str = "gauss_newton") -> Matvec:
    """The follower Fisher F as a linear map u ↦ F u, linearised once at theta_F (docs/algorithm.md, the leader's CG
    solve; the leader's Stackelberg gradient).

    F = ∇²_θF mean_{real nodes} Σ_dims KL(π_θF(·|node) ‖ stopgrad π_θF(·|node)) for a per-node Gaussian.
    `dist_fn(theta) -> (mean [S, N, ...], log_std (broadcastable to mean), node_mask [S, N])`; node_mask must be
    0 on padded nodes AND on every node of padded samples/episodes (the mean is over nodes, not states:
    docs/algorithm.md, where the paper and the reference code disagree). form="hessian": jvp of grad of the self-KL (the
    reference's double backward). form="gauss_newton" (default, cheaper, PSD by construction, exact at the reference
    point because the KL's output gradient vanishes there): F u = J_μᵀ diag(w/σ²) J_μ u + 2 J_ℓᵀ diag(w) J_ℓ u, one jvp
    + one vjp.
    """
    if form == "hessian":
        mean0, log_std0, mask = jax.lax.stop_gradient(dist_fn(theta_F))

        def self_kl(theta):
            mean, log_std, _ = dist_fn(theta)
            kl = gaussian_kl(mean, jnp.broadcast_to(log_std, mean.shape), mean0, log_std0)
            return jnp.sum(kl * _node_weights(mask, mean))

        return hessian_vector_product(self_kl, theta_F)
    if form != "gauss_newton":
        raise ValueError(f"unknown Fisher form {form!r}")

    (mean0, log_std0), jvp, vjp, mask = linearise_dist(dist_fn, theta_F)
    return gauss_newton_fisher(jvp, vjp, log_std0, _node_weights(mask, mean0))


def linearise_dist(dist_fn: Callable, theta_F: Params, reverse_dist_fn: Callable | None = None):
    """One linearisation of the follower's distribution outputs at theta_F: ((mean, log_std broadcast to mean),
    jvp, vjp (its transpose), node_mask), for `gauss_newton_fisher` and `shared_follower_linearisation`.
    ``reverse_dist_fn``: the same function differentiable in reverse mode, for a ``dist_fn`` that is only
    differentiable in forward mode (fused blocks, `networks.Networks.fused`): the vjp is then its VJP."""

    def outputs(fn):
        def out(theta):
            mean, log_std, mask = fn(theta)
            return (mean, jnp.broadcast_to(log_std, mean.shape)), jax.lax.stop_gradient(mask)

        return out

    dist0, jvp, mask = jax.linearize(outputs(dist_fn), theta_F, has_aux=True)
    if reverse_dist_fn is None:
        return dist0, jvp, jax.linear_transpose(jvp, theta_F), mask
    return dist0, jvp, jax.vjp(outputs(reverse_dist_fn), theta_F, has_aux=True)[1], mask


def gauss_newton_fisher(jvp: Callable, vjp: Callable, log_std0, w) -> Matvec:
    """u ↦ J_μᵀ diag(w/σ²) J_μ u + 2 J_ℓᵀ diag(w) J_ℓ u from the distribution outputs' jvp/vjp at the reference point
    (`fisher_vector_product`, form "gauss_newton"); w: the per-element weights of the mean over real nodes."""
    w_mean, w_log_std = w * jnp.exp(-2.0 * log_std0), 2.0 * w

    def fvp(u):
        d_mean, d_log_std = jvp(u)
        return vjp((w_mean * d_mean, w_log_std * d_log_std))[0]

    return fvp


class FollowerLinearisation(NamedTuple):
    """The follower's per-state log-probs at theta_F and their linear maps (docs/algorithm.md, the leader's
    Stackelberg gradient): `jvp(u) -> [E, m]`, `vjp(ct) -> θ_F-like` (v = vjp(∇J_c)), and the Gauss–Newton Fisher
    `fvp` when it was built from the same linearisation (else None)."""

    logp: jax.Array
    jvp: Callable
    vjp: Callable
    fvp: Matvec | None


def follower_linearisation(follower_logp: Callable, theta_F: Params) -> FollowerLinearisation:
    """One linearisation of `follower_logp(θ_F) -> [E, m]` (v by its transpose, d_e by its jvp); no Fisher."""
    logp, jvp = jax.linearize(follower_logp, theta_F)
    transpose = jax.linear_transpose(jvp, theta_F)
    return FollowerLinearisation(logp, jvp, lambda ct: transpose(ct)[0], None)


def shared_follower_linearisation(
    dist_fn: Callable, logp_of_dist: Callable, theta_F: Params, reverse_dist_fn: Callable | None = None
) -> FollowerLinearisation:
    """One linearisation of the control network's (mean, log_std) serving both v and the Fisher (docs/algorithm.md,
    the leader's CG solve): log-probs logp_F = `logp_of_dist(mean, log_std) -> [E, m]` (log_std broadcast to mean)
    are a cheap function of the outputs, so their jvp/vjp are the chain rule through that function composed with
    the outputs' jvp/vjp, and `fvp` is `gauss_newton_fisher` of the same jvp/vjp. Equals `follower_linearisation`
    of logp_of_dist ∘ dist_fn plus `fisher_vector_product(dist_fn, θ_F)` with one network forward instead of two.
    ``reverse_dist_fn``: as `linearise_dist`."""
    (mean0, log_std0), dist_jvp, dist_vjp, mask = linearise_dist(dist_fn, theta_F, reverse_dist_fn)
    logp, logp_jvp = jax.linearize(logp_of_dist, mean0, log_std0)
    logp_vjp = jax.linear_transpose(logp_jvp, mean0, log_std0)
    fvp = gauss_newton_fisher(dist_jvp, dist_vjp, log_std0, _node_weights(mask, mean0))
    return FollowerLinearisation(logp, lambda u: logp_jvp(*dist_jvp(u)), lambda ct: dist_vjp(logp_vjp(ct))[0], fvp)


def curvature_operator(
    curvature: str,
    theta_F: Params,
    dist_fn: Callable | None = None,
    follower_loss: Callable | None = None,
    fvp_form: str = "gauss_newton",
) -> Matvec:
    """Undamped follower curvature u ↦ H u for the modes of the module docstring (docs/algorithm.md, the leader's CG
    solve, paper Fig. Hessian)."""
    if curvature not in CURVATURES:
        raise ValueError(f"curvature must be one of {CURVATURES}, got {curvature!r}")
    if curvature == "fisher":
        return fisher_vector_product(dist_fn, theta_F, fvp_form)
    hess_loss = hessian_vector_product(follower_loss, theta_F)  # ∇²J_c, J_c the follower LOSS
    if curvature == "analytic":
        return hess_loss
    fvp = fisher_vector_product(dist_fn, theta_F, fvp_form)
    return lambda u: jax.tree.map(jnp.subtract, fvp(u), hess_loss(u))  # ∇²(KL − J_c)


# ------------------------------------------------- implicit term (docs/algorithm.md, the leader's Stackelberg gradient)
def _is_static_inf(x) -> bool:
    """True when x is a Python/NumPy number equal to ±inf (then CG is skipped at trace time, docs/algorithm.md,
    decoupled PPO)."""
    return isinstance(x, numbers.Real) and math.isinf(x)


def implicit_correction(
    cross_vjp: Matvec,
    curvature_matvec: Matvec | None,
    v: Params,
    damping=5.0,
    max_iters: int = 20,
    rtol: float = 1e-3,
    atol: float = 1e-8,
    x0: Params | None = None,
    preconditioner: str | None = None,
    probes: int = 4,
):
    """g_δ = K s with s = (H + λI)⁻¹ v, K the leader-follower cross-derivative (paper Eq. final surrogate).

    Generic over closures: `cross_vjp(s)` returns ∇²_{θL θF}(cross loss)·s as a pytree like θ_L and
    `curvature_matvec(u)` = H u. λ = inf (a Python number) skips CG and returns g_δ = 0 without calling
    `curvature_matvec` (docs/algorithm.md, decoupled PPO; info: 0 iterations, residual ‖v‖/(‖v‖+1e-12));
    a traced inf gives the same result by masking (CG still runs, with λ = 1). λ = 0 is the undamped operator.
    `x0` warm-starts CG (None: x₀ = 0, the reference); `preconditioner` "jacobi" preconditions it with
    `jacobi_inverse_diagonal` of `probes` probes (None: plain CG). Returns (g_delta, s, CGInfo).
    """
    if _is_static_inf(damping):
        s = jax.tree.map(jnp.zeros_like, v)
        g_delta = jax.tree.map(lambda x: jnp.zeros(x.shape, x.dtype), jax.eval_shape(cross_vjp, s))
        b_norm = tree_norm(v)
        return g_delta, s, CGInfo(jnp.zeros((), jnp.int32), b_norm / (b_norm + 1e-12), jnp.array(False))
    skip = jnp.isinf(damping)
    lam = jnp.where(skip, 1.0, damping)
    if preconditioner not in (None, "jacobi"):
        raise ValueError(f"unknown CG preconditioner {preconditioner!r}")
    with jax.named_scope("cg"):
        inv_diag = None
        if preconditioner == "jacobi":
            inv_diag = jacobi_inverse_diagonal(curvature_matvec, v, lam, probes)
        damped = lambda u: _axpy(lam, u, curvature_matvec(u))  # noqa: E731
        s, info = conjugate_gradient(damped, v, max_iters, rtol, atol, x0, inv_diag)
    s = jax.tree.map(lambda x: jnp.where(skip, jnp.zeros_like(x), x), jax.lax.stop_gradient(s))
    info = info._replace(
        iterations=jnp.where(skip, 0, info.iterations), stopped_on_curvature=info.stopped_on_curvature & ~skip
    )
    return cross_vjp(s), s, info


class StackelbergBatch(NamedTuple):
    """Fixed data of one leader minibatch of E episodes, padded to static shapes (docs/algorithm.md, the update: order
    of minibatches)."""

    leader_old_logp: jax.Array  # [E, T] per-state log-probs of the design transitions at θ_L,old
    leader_adv: jax.Array  # [E, T] design advantages Â
    leader_mask: jax.Array  # [E, T] 1 = real design transition
    follower_old_logp: jax.Array  # [E, m] the m paired control samples per episode
    follower_adv: jax.Array  # [E, m] control advantages B̂
    follower_mask: jax.Array  # [E, m]
    episode_mask: jax.Array  # [E] 1 = real episode (a minibatch may be partially filled)


def _leader_mean_ratio(logp_L, batch):
    """l̄_e = mean_t r_et (unclipped), [E]."""
    return masked_mean(ratio(logp_L, batch.leader_old_logp, batch.leader_mask), batch.leader_mask, axis=1)


def _follower_mean_surrogate(logp_F, batch):
    """f̄_e = mean_j ρ_ej B̂_ej (unclipped), [E]."""
    rho = ratio(logp_F, batch.follower_old_logp, batch.follower_mask)
    return masked_mean(rho * batch.follower_adv, batch.follower_mask, axis=1)


def cross_loss(logp_L, logp_F, batch: StackelbergBatch):
    """J_a = −mean_e l̄_e · f̄_e over real episodes; no clipping, no γ^T, no c (docs/algorithm.md, the clipped
    surrogates; where the paper and the reference code disagree)."""
    return -masked_mean(_leader_mean_ratio(logp_L, batch) * _follower_mean_surrogate(logp_F, batch), batch.episode_mask)


def cross_term_double_backward(theta_L, theta_F, batch, leader_logp, follower_logp, s):
    """Reference form of docs/algorithm.md, the leader's Stackelberg gradient: g_a = ∇_θF J_a, s₂ = ⟨g_a, s⟩, g_δ = ∇_θL
    s₂ (reverse over reverse)."""

    def s2(t_L):
        g_a = jax.grad(lambda t_F: cross_loss(leader_logp(t_L), follower_logp(t_F), batch))(theta_F)
        return tree_vdot(g_a, s)

    return jax.grad(s2)(theta_L)


def implicit_leader_gradient(
    theta_L: Params,
    theta_F: Params,
    batch: StackelbergBatch,
    leader_logp: Callable[[Params], jax.Array],
    follower_logp: Callable[[Params], jax.Array],
    follower_dist: Callable | None = None,
    *,
    clip: float | None = 0.2,
    damping=5.0,
    gradient_ratio_limit=1.0,
    s_gradient_limit=-1.0,
    curvature: str = "fisher",
    fvp_form: str = "gauss_newton",
    cross_form: str = "jvp",
    cg_max_iters: int = 20,
    cg_rtol: float = 1e-3,
    cg_atol: float = 1e-8,
    follower_logp_of_dist: Callable | None = None,
    cg_x0: Params | None = None,
    cg_preconditioner: str | None = None,
    cg_probes: int = 4,
    return_solution: bool = False,
    follower_dist_reverse: Callable | None = None,
):
    """The leader's Stackelberg LOSS gradient g = g_surr − α g_δ on one leader minibatch (docs/algorithm.md, the clipped
    surrogates).

    `leader_logp(θ_L) -> [E, T]` and `follower_logp(θ_F) -> [E, m]` are per-state log-probs (summed over nodes);
    `follower_dist(θ_F) -> (mean, log_std, node_mask)` describes the follower states for the Fisher ("fisher*"
    modes only). v = ∇J_c; s = CG(H + λI, v); g_δ = ∇²_{θL θF} J_a · s, by `cross_form` "jvp" (docs/algorithm.md, the
    leader's Stackelberg gradient: d_e = JVP of f̄_e along s, g_δ = VJP of −mean_e sg(d_e) l̄_e) or "double_backward"
    (docs/algorithm.md, the leader's Stackelberg gradient); then the norm-ratio cap α (limit ≤ 0: off) and the
    element-wise `s_gradient_limit` clamp (≤ 0: off). clip=None removes PPO clipping everywhere (the "SID-only"
    ablation); damping=inf gives g = g_surr exactly (docs/algorithm.md, decoupled PPO). `damping`,
    `gradient_ratio_limit`, `s_gradient_limit`, `cg_*` and a float `clip` may be traced (vmap over a hyper-parameter
    grid); None-ness of clip, `curvature`, `fvp_form` and `cross_form` are static. Cost (docs/algorithm.md, the leader's
    Stackelberg gradient): one leader forward + 2 VJPs, one follower linearisation (v by its transpose, d by its jvp),
    per CG step one jvp + one vjp of `follower_dist` (Gauss–Newton form), which linearises the control network a
    second time. With `follower_logp_of_dist(mean, log_std) -> [E, m]` (log-probs of the follower samples from
    `follower_dist`'s outputs, log_std broadcast to mean) and the Gauss–Newton Fisher, one linearisation of
    `follower_dist` serves v, d and the Fisher (`shared_follower_linearisation`); other modes ignore it, and
    `follower_dist_reverse`, the same function for reverse mode where `follower_dist` runs forward mode alone
    (`linearise_dist`), serves that shared linearisation only. `cg_x0`,
    `cg_preconditioner` and `cg_probes` go to `implicit_correction`. Returns (g like θ_L, metrics dict of scalars;
    `delta_scale` = α, `*_raw` = before the cap), and s as a third element with `return_solution`.
    """
    b = batch
    # Leader: one forward, two VJPs (g_surr and g_δ) through the same linearisation (docs/algorithm.md, the leader's
    # Stackelberg gradient).
    logp_L, leader_vjp = jax.vjp(leader_logp, theta_L)
    loss_L, dloss_L = jax.value_and_grad(clipped_surrogate)(
        logp_L, b.leader_old_logp, b.leader_adv, b.leader_mask, clip
    )
    g_surr = leader_vjp(dloss_L)[0]
    # Follower: one linearisation gives v (transpose) and d_e (jvp), and with a shared one the Fisher too.
    shared = follower_logp_of_dist is not None and follower_dist is not None
    shared &= curvature == "fisher" and fvp_form == "gauss_newton"
    if follower_dist_reverse is not None and not shared:
        raise ValueError("follower_dist_reverse serves the shared Gauss-Newton linearisation (curvature 'fisher') only")
    if shared:
        lin = shared_follower_linearisation(follower_dist, follower_logp_of_dist, theta_F, follower_dist_reverse)
    else:
        lin = follower_linearisation(follower_logp, theta_F)
    logp_F, follower_jvp = lin.logp, lin.jvp
    loss_F, dloss_F = jax.value_and_grad(clipped_surrogate)(
        logp_F, b.follower_old_logp, b.follower_adv, b.follower_mask, clip
    )
    v = lin.vjp(dloss_F)

    def cross_vjp(s):
        if cross_form == "double_backward":
            return cross_term_double_backward(theta_L, theta_F, b, leader_logp, follower_logp, s)
        d = jax.jvp(lambda lp: _follower_mean_surrogate(lp, b), (logp_F,), (follower_jvp(s),))[1]

        def weighted(lp):
            return -masked_mean(jax.lax.stop_gradient(d) * _leader_mean_ratio(lp, b), b.episode_mask)

        return leader_vjp(jax.grad(weighted)(logp_L))[0]

    if cross_form not in ("jvp", "double_backward"):
        raise ValueError(f"unknown cross_form {cross_form!r}")
    matvec = None
    if not _is_static_inf(damping):

        def follower_loss(t_F):
            return clipped_surrogate(follower_logp(t_F), b.follower_old_logp, b.follower_adv, b.follower_mask, clip)

        matvec = lin.fvp or curvature_operator(curvature, theta_F, follower_dist, follower_loss, fvp_form)
    g_delta_raw, s, info = implicit_correction(
        cross_vjp, matvec, v, damping, cg_max_iters, cg_rtol, cg_atol, cg_x0, cg_preconditioner, cg_probes
    )

    # Norm-ratio cap, then the element-wise clamp (docs/algorithm.md, the leader's Stackelberg gradient; where the paper
    # and the reference code disagree).
    g_surr_norm, g_delta_norm_raw = tree_norm(g_surr), tree_norm(g_delta_raw)
    ratio = g_delta_norm_raw / (g_surr_norm + 1e-12)
    scale = jnp.where(
        (gradient_ratio_limit > 0) & (ratio > gradient_ratio_limit), gradient_ratio_limit / (ratio + 1e-12), 1.0
    )
    g_delta = jax.tree.map(lambda x: x * scale.astype(x.dtype), g_delta_raw)
    g_delta = jax.tree.map(
        lambda x: jnp.where(s_gradient_limit > 0, jnp.clip(x, -s_gradient_limit, s_gradient_limit), x), g_delta
    )
    g = jax.tree.map(jnp.subtract, g_surr, g_delta)

    g_delta_norm = tree_norm(g_delta)
    metrics = {
        "leader_loss": loss_L,
        "follower_loss": loss_F,
        "cross_loss": cross_loss(logp_L, logp_F, b),
        "cg_iterations": info.iterations,
        "cg_residual": info.residual,
        "cg_stopped_on_curvature": info.stopped_on_curvature,
        "v_norm": tree_norm(v),
        "s_norm": tree_norm(s),
        "g_surr_norm": g_surr_norm,
        "g_delta_norm_raw": g_delta_norm_raw,
        "g_delta_norm": g_delta_norm,
        "delta_scale": scale,
        "cos_surr_delta": tree_vdot(g_surr, g_delta) / (g_surr_norm * g_delta_norm + 1e-12),
    }
    for who, logp, old, mask in (
        ("leader", logp_L, b.leader_old_logp, b.leader_mask),
        ("follower", logp_F, b.follower_old_logp, b.follower_mask),
    ):
        metrics.update({f"{who}_{k}": x for k, x in ratio_metrics(logp, old, mask, clip).items()})
    return (g, metrics, s) if return_solution else (g, metrics)
