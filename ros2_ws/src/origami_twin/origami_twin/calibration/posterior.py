"""Optional Bayesian posterior by ensemble MCMC (``emcee``), and the prediction band it implies.

The log posterior of the unknowns ``x`` (SI) is ``-0.5 * sum rho(r^2)`` over the fit's
normalised residuals (priors included; the robust loss of the fit), ``-inf`` outside the bounds.
The walkers start in a small Gaussian ball (the Gauss-Newton covariance) about the estimate.
Each walker's log probability is one set of trial simulations, evaluated through ``map_fn``
(emcee's ``pool`` interface: any object with a ``map`` method).

From the chain: the posterior mean and sd of every unknown, and for each trial the 2.5/97.5 %
quantiles of the deployment time and of theta1(t) over a thinned set of posterior draws.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from origami_twin.calibration.fit import Evaluator, FitResult, MapFn, serial_map
from origami_twin.calibration.uncertainty import Uncertainty


@dataclass
class Posterior:
    """MCMC outcome (SI).

    Attributes:
        labels: unknown labels.
        samples: (k, n) flattened chain after burn-in.
        mean, sd: posterior mean and sd per unknown.
        acceptance: mean acceptance fraction.
        deploy_band_s: trial name -> (2.5 %, 50 %, 97.5 %) deployment time (s).
        theta1_band_rad: trial name -> (n_stamps, 2) 2.5 / 97.5 % theta1 (rad).
    """

    labels: list[str]
    samples: np.ndarray
    mean: np.ndarray
    sd: np.ndarray
    acceptance: float
    deploy_band_s: dict[str, tuple[float, float, float]]
    theta1_band_rad: dict[str, np.ndarray]

    def summary(self) -> dict[str, Any]:
        """JSON-ready summary."""
        return {"labels": self.labels, "mean": self.mean.tolist(), "sd": self.sd.tolist(),
                "acceptance": self.acceptance, "samples": int(self.samples.shape[0]),
                "deploy_band_s": {k: list(v) for k, v in self.deploy_band_s.items()}}


class _Pool:
    def __init__(self, map_fn: MapFn) -> None:
        self.map_fn = map_fn

    def map(self, fn: Callable[[Any], Any], items: Any) -> list[Any]:
        return self.map_fn(fn, list(items))


def sample_posterior(
    result: FitResult,
    unc: Uncertainty,
    *,
    walkers: int | None = None,
    steps: int = 40,
    burn: int = 10,
    draws: int = 20,
    seed: int = 0,
    map_fn: MapFn = serial_map,
) -> Posterior:
    """Run emcee about the estimate of ``result`` (see the module docstring)."""
    import emcee

    pb = result.problem
    loss = pb.settings.loss
    f = pb.settings.f_scale
    n = pb.n
    walkers = walkers or max(2 * n + 2, 8)
    serial = Evaluator(pb, serial_map)

    def rho(r2: np.ndarray) -> np.ndarray:
        z = r2 / f**2
        if loss == "soft_l1":
            return f**2 * 2 * (np.sqrt(1 + z) - 1)
        if loss == "huber":
            return f**2 * np.where(z <= 1, z, 2 * np.sqrt(z) - 1)
        if loss == "cauchy":
            return f**2 * np.log1p(z)
        return r2

    def log_prob(x: np.ndarray) -> float:
        if np.any(x < pb.lower) or np.any(x > pb.upper):
            return -np.inf
        r, _ = serial.residuals(x)
        return float(-0.5 * np.sum(rho(r * r)))

    rng = np.random.default_rng(seed)
    sd = np.sqrt(np.clip(np.diag(unc.covariance), 0, None))
    sd = np.where(sd > 0, sd, 1e-3 * (pb.upper - pb.lower))
    sd = np.minimum(sd, 0.05 * (pb.upper - pb.lower))
    p0 = np.clip(result.x + 0.3 * sd * rng.standard_normal((walkers, n)),
                 pb.lower + 1e-9, pb.upper - 1e-9)
    sampler = emcee.EnsembleSampler(walkers, n, log_prob, pool=_Pool(map_fn))
    sampler.random_state = np.random.RandomState(int(rng.integers(2**31))).get_state()
    sampler.run_mcmc(p0, steps, progress=False)
    chain = sampler.get_chain(discard=min(burn, steps - 1), flat=True)
    picks = chain[rng.choice(chain.shape[0], size=min(draws, chain.shape[0]), replace=False)]
    sims = map_fn(lambda x: serial.residuals(x)[1], list(picks))
    deploy: dict[str, tuple[float, float, float]] = {}
    theta: dict[str, np.ndarray] = {}
    for i, trial in enumerate(pb.trials):
        d = np.array([s[i].deployment_time if s[i].deployment_time is not None else np.nan
                      for s in sims])
        deploy[trial.name] = tuple(float(v) for v in np.nanpercentile(d, [2.5, 50, 97.5]))
        th = np.stack([s[i].states[:, 0] for s in sims])
        theta[trial.name] = np.column_stack([np.nanpercentile(th, 2.5, axis=0),
                                             np.nanpercentile(th, 97.5, axis=0)])
    return Posterior([pb.label(j) for j in range(n)], chain, chain.mean(axis=0),
                     chain.std(axis=0), float(np.mean(sampler.acceptance_fraction)), deploy, theta)
