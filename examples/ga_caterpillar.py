"""Evolve the caterpillar segment's lumped parameters with a genetic algorithm (DEAP), with
realizability by softbot's prism model as a constraint: the paper's future work (McHugh,
Saunders & Rife, IMECE 2009, section VI: "impose constraints similar to equations (5)-(19)
on the genetic algorithm").

An individual is one segment's lumped model: its mass m, axial stiffness k, minor radius Rga
and minor length Lga, each within +-25 % of the paper's Table 1 / Table 2 values. Its major
element is a solid block 2 Rga x 2 Rga x 2 Lga (Table 1's inertias are exactly those of that
block at Table 2's mass), so the prism targets are

    mass = m, com.y = 2 Rga, k_axial = k,
    Ixx = m (2 Rga)^2 / 6, Iyy = Izz = m ((2 Lga)^2 + (2 Rga)^2) / 12,

with Rga and Lga passed to the spec as params (they set the segment's length and its feet).

Objective (a simple stated one): the most room per gram -- the lowest mean density
m / (2 Rga x 2 Rga x 2 Lga) of the segment's envelope, for a hollow body that carries a
payload -- with an axial spring-mass frequency sqrt(k/m) / 2 pi of at least F_MIN = 12 Hz
(stiff enough for the gait), subject to the prism model realizing the lumped targets
(softbot: every target within 0.1 %, every wall >= 2 mm). Light and large pulls against
realizable (thin walls), so the optimum lies on the prism model's boundary. Infeasible
individuals rank behind every feasible one (fitness >= INFEASIBLE) by how far they are from
feasibility. Each generation is evaluated in one softbot.batch call (all cores, GIL released).

    python examples/ga_caterpillar.py --population 40 --generations 15
"""

from __future__ import annotations

import argparse
import math
import pathlib
import random
from typing import Dict, List, Sequence, Tuple

from deap import base, creator, tools

import softbot

SPEC = str(pathlib.Path(__file__).resolve().parents[1] / "specs" / "caterpillar.softbot")
F_MIN = 12.0  # Hz
INFEASIBLE = 1e4  # fitness of the best infeasible individual (feasible ones: 300-1500 kg/m^3)
# Gene ranges (SI): +-25 % around Table 1 (Rga, Lga) and Table 2 (mass, k_axial).
RANGES: Dict[str, Tuple[float, float]] = {
    "mass": (0.75 * 20.6e-3, 1.25 * 20.6e-3),
    "k_axial": (0.75 * 152.0, 1.25 * 152.0),
    "Rga": (0.75 * 14.3e-3, 1.25 * 14.3e-3),
    "Lga": (0.75 * 19.3e-3, 1.25 * 19.3e-3),
}
GENES = list(RANGES)


def lumped(genes: Sequence[float]) -> Dict[str, float]:
    """The lumped parameters (SI) of genes in [0, 1]."""
    return {g: lo + (hi - lo) * min(1.0, max(0.0, u)) for g, (u, (lo, hi)) in zip(GENES, zip(genes, RANGES.values()))}


def job(genes: Sequence[float], ident: object, starts: int) -> dict:
    """The softbot batch job of an individual: params Rga, Lga; the six prism targets."""
    p = lumped(genes)
    m, k, r, length = p["mass"], p["k_axial"], p["Rga"], p["Lga"]
    return {
        "id": ident,
        "params": {"Rga": f"{r!r}m", "Lga": f"{length!r}m"},
        "targets": {
            "mass": f"{m!r}kg",
            "com.y": f"{2 * r!r}m",
            "k_axial": f"{k!r}N/m",
            "Ixx": f"{m * (2 * r) ** 2 / 6!r}kg*m^2",
            "Iyy": f"{m * ((2 * length) ** 2 + (2 * r) ** 2) / 12!r}kg*m^2",
            "Izz": f"{m * ((2 * length) ** 2 + (2 * r) ** 2) / 12!r}kg*m^2",
        },
        "starts": starts,
    }


def frequency(genes: Sequence[float]) -> float:
    p = lumped(genes)
    return math.sqrt(p["k_axial"] / p["mass"]) / (2 * math.pi)


def envelope_density(genes: Sequence[float]) -> float:
    """The segment's mass over its envelope 2 Rga x 2 Rga x 2 Lga, kg/m^3."""
    p = lumped(genes)
    return p["mass"] / (8 * p["Rga"] ** 2 * p["Lga"])


def fitness(genes: Sequence[float], result: dict) -> float:
    """To minimize: the envelope density (kg/m^3) when feasible; past INFEASIBLE by the distance
    from feasibility otherwise (a realizability miss weighs 1000 per 1 % of mean target error)."""
    shortfall = max(0.0, F_MIN - frequency(genes)) / F_MIN
    if "error" in result:
        return 100 * INFEASIBLE
    miss = 0.0 if result["met"] else max(s["mean_rel_error"] or 1.0 for s in result["segments"])
    if shortfall == 0.0 and miss == 0.0:
        return envelope_density(genes)
    return INFEASIBLE + 1e5 * miss + 1e4 * shortfall


def evaluate(population: List[list], starts: int, spec: str = SPEC) -> List[dict]:
    """Evaluate a whole population in one batch; set each individual's fitness."""
    results = softbot.batch(spec, [job(ind, i, starts) for i, ind in enumerate(population)])
    for ind, result in zip(population, results):
        ind.fitness.values = (fitness(ind, result),)
        ind.result = result
    return results


def evolve(population: int = 40, generations: int = 15, seed: int = 0, starts: int = 8, spec: str = SPEC):
    """Run the GA; return (best individual, its batch result, per-generation best fitness)."""
    if not hasattr(creator, "FitnessMin"):
        creator.create("FitnessMin", base.Fitness, weights=(-1.0,))
        creator.create("Individual", list, fitness=creator.FitnessMin)
    rng = random.Random(seed)
    random.seed(seed)  # DEAP's operators draw from the module's generator
    toolbox = base.Toolbox()
    toolbox.register("individual", tools.initIterate, creator.Individual, lambda: [rng.random() for _ in GENES])
    toolbox.register("mate", tools.cxBlend, alpha=0.3)
    toolbox.register("mutate", tools.mutGaussian, mu=0.0, sigma=0.1, indpb=0.5)
    toolbox.register("select", tools.selTournament, tournsize=3)
    pop = [toolbox.individual() for _ in range(population)]
    evaluate(pop, starts, spec)
    best = tools.HallOfFame(1)
    best.update(pop)
    history = [best[0].fitness.values[0]]
    for _ in range(generations):
        offspring = [toolbox.clone(i) for i in toolbox.select(pop, len(pop))]
        for a, b in zip(offspring[::2], offspring[1::2]):
            if rng.random() < 0.7:
                toolbox.mate(a, b)
                del a.fitness.values, b.fitness.values
        for ind in offspring:
            if rng.random() < 0.3:
                toolbox.mutate(ind)
                del ind.fitness.values
            ind[:] = [min(1.0, max(0.0, u)) for u in ind]
        fresh = [i for i in offspring if not i.fitness.valid]
        if fresh:
            evaluate(fresh, starts, spec)
        offspring[0] = toolbox.clone(best[0])  # elitism: keep the best so far
        pop = offspring
        best.update(pop)
        history.append(best[0].fitness.values[0])
    return best[0], best[0].result, history


def describe(genes: Sequence[float], spec: str = SPEC) -> str:
    """The best individual's lumped parameters and its prism design (softbot.compile)."""
    p = lumped(genes)
    j = job(genes, "best", 16)
    report = softbot.compile(spec, params=j["params"], targets=j["targets"])
    lines = [
        f"best individual: mass {p['mass'] * 1e3:.2f} g, k_axial {p['k_axial']:.1f} N/m, "
        f"Rga {p['Rga'] * 1e3:.2f} mm, Lga {p['Lga'] * 1e3:.2f} mm, "
        f"axial frequency {frequency(genes):.2f} Hz (>= {F_MIN} Hz), "
        f"envelope density {envelope_density(genes):.1f} kg/m^3",
    ]
    for seg in report["segments"]:
        lines.append(
            f"segment {seg['name']}: met {seg['met']}, mean relative error {seg['mean_rel_error']:.2e}"
        )
        for q, t in seg["targets"].items():
            lines.append(f"  {q:8} target {t['target']:.4e}  achieved {t['achieved']:.4e}")
        lines.append("  prisms (mm):   h        w        l        xc       yc")
        for pr in seg["prisms"]:
            if pr["mirror_of"] is None:
                lines.append(
                    f"  {pr['sign']:+d} {pr['name']:12} "
                    + " ".join(f"{pr[k] * 1e3:8.3f}" for k in ("h", "w", "l", "xc", "yc"))
                )
        limiting = [c["name"] for c in seg["constraints"] if c["active"]]
        lines.append(f"  active constraints: {', '.join(limiting) or 'none'}")
    for body in report["body"]:
        lines.append(f"body {body['name']}: {body['count']} segments, {body['mass'] * 1e3:.2f} g, joints ok {body['joints_ok']}")
    return "\n".join(lines)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--population", type=int, default=40)
    ap.add_argument("--generations", type=int, default=15)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--starts", type=int, default=8, help="multistart starts per evaluation")
    args = ap.parse_args()
    best, result, history = evolve(args.population, args.generations, args.seed, args.starts)
    print(
        f"best fitness per generation (envelope density, kg/m^3; >= {INFEASIBLE:g}: infeasible):",
        " ".join(f"{h:.1f}" for h in history),
    )
    print(describe(best))


if __name__ == "__main__":
    main()
