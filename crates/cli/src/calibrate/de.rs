//! Differential evolution (Storn & Price 1997, DE/rand/1/bin) minimising in a box, for a
//! rugged, partly discrete objective: no gradients, no simplex to collapse on a plateau.
//!
//! Each generation's trials are handed to the caller as one batch (to evaluate in
//! parallel). The mutation factor is dithered per generation in [0.5, 1); a trial
//! coordinate outside the box is put back halfway between its base vector's coordinate and
//! the bound it crossed. Deterministic for a given seed.

/// A small deterministic generator (SplitMix64), enough for DE's draws.
#[derive(Debug, Clone)]
pub struct Rng(u64);

impl Rng {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Self {
        Rng(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform index in 0..n (n > 0).
    pub fn below(&mut self, n: usize) -> usize {
        (self.unit() * n as f64) as usize % n.max(1)
    }
}

/// The per-generation report: (generation, evaluations, best x, best value) → go on?
pub type Report<'a> = dyn FnMut(usize, usize, &[f64], f64) -> bool + 'a;

/// Settings of a run.
#[derive(Debug, Clone, Copy)]
pub struct Settings {
    /// Population size (≥ 4).
    pub population: usize,
    /// Crossover rate.
    pub crossover: f64,
    /// Most objective evaluations (the first population included).
    pub max_evals: usize,
    /// Seed of the draws.
    pub seed: u64,
}

/// The result.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// Every member of the final population with its value, best first.
    pub population: Vec<(Vec<f64>, f64)>,
    /// Evaluations made.
    pub evals: usize,
    /// Generations after the first population.
    pub generations: usize,
}

/// Minimises over the box [lo, hi]. `start` (clamped) is the first member; the others are a
/// Latin hypercube sample of the box. `eval` gets a batch and returns one value each (NaN
/// counts as +∞). `report(generation, evals, best x, best f)` is called after every
/// generation; it returns false to stop early (a time bound).
pub fn minimize(
    eval: &mut dyn FnMut(&[Vec<f64>]) -> Vec<f64>,
    start: &[f64],
    lo: &[f64],
    hi: &[f64],
    s: Settings,
    report: &mut Report<'_>,
) -> Outcome {
    let d = start.len();
    let np = s.population.max(4);
    let mut rng = Rng::new(s.seed);
    let mut pop: Vec<Vec<f64>> = Vec::with_capacity(np);
    pop.push((0..d).map(|j| start[j].clamp(lo[j], hi[j])).collect());
    // Latin hypercube for the rest: each coordinate's np − 1 strata in a random order.
    let strata: Vec<Vec<usize>> = (0..d)
        .map(|_| {
            let mut p: Vec<usize> = (0..np - 1).collect();
            for i in (1..p.len()).rev() {
                p.swap(i, rng.below(i + 1));
            }
            p
        })
        .collect();
    for i in 0..np - 1 {
        pop.push(
            strata
                .iter()
                .enumerate()
                .map(|(j, st)| {
                    let u = (st[i] as f64 + rng.unit()) / (np - 1) as f64;
                    lo[j] + u * (hi[j] - lo[j])
                })
                .collect(),
        );
    }
    let clean = |v: Vec<f64>| -> Vec<f64> {
        v.into_iter()
            .map(|f| if f.is_nan() { f64::INFINITY } else { f })
            .collect()
    };
    let mut fit = clean(eval(&pop));
    let mut evals = np;
    let mut generations = 0;
    let best = |fit: &[f64]| (0..fit.len()).fold(0, |b, i| if fit[i] < fit[b] { i } else { b });
    let b = best(&fit);
    let mut go = report(0, evals, &pop[b], fit[b]);
    while go && evals + np <= s.max_evals {
        let f = 0.5 + 0.5 * rng.unit();
        let trials: Vec<Vec<f64>> = (0..np)
            .map(|i| {
                let mut pick = |not: &[usize]| loop {
                    let r = rng.below(np);
                    if !not.contains(&r) {
                        break r;
                    }
                };
                let r1 = pick(&[i]);
                let r2 = pick(&[i, r1]);
                let r3 = pick(&[i, r1, r2]);
                let jr = rng.below(d);
                (0..d)
                    .map(|j| {
                        if j == jr || rng.unit() < s.crossover {
                            let v = pop[r1][j] + f * (pop[r2][j] - pop[r3][j]);
                            if v < lo[j] {
                                0.5 * (pop[r1][j] + lo[j])
                            } else if v > hi[j] {
                                0.5 * (pop[r1][j] + hi[j])
                            } else {
                                v
                            }
                        } else {
                            pop[i][j]
                        }
                    })
                    .collect()
            })
            .collect();
        let tf = clean(eval(&trials));
        evals += np;
        generations += 1;
        for (i, (t, v)) in trials.into_iter().zip(tf).enumerate() {
            if v <= fit[i] {
                pop[i] = t;
                fit[i] = v;
            }
        }
        let b = best(&fit);
        go = report(generations, evals, &pop[b], fit[b]);
    }
    let mut population: Vec<(Vec<f64>, f64)> = pop.into_iter().zip(fit).collect();
    population.sort_by(|a, b| a.1.total_cmp(&b.1));
    Outcome {
        population,
        evals,
        generations,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rastrigin in 2-D (global minimum 0 at the origin among ~120 local minima in the box
    /// [−5.12, 5.12]²; a local method from (4, 4) stops in a local minimum at f ≈ 32): DE
    /// with 20 members and 3000 evaluations reaches the global basin (f < 1e-3) from there.
    #[test]
    fn finds_the_global_minimum_of_rastrigin() {
        let rastrigin = |x: &[f64]| -> f64 {
            20.0 + x
                .iter()
                .map(|v| v * v - 10.0 * (2.0 * std::f64::consts::PI * v).cos())
                .sum::<f64>()
        };
        let mut eval = |xs: &[Vec<f64>]| xs.iter().map(|x| rastrigin(x)).collect();
        let s = Settings {
            population: 20,
            crossover: 0.9,
            max_evals: 3000,
            seed: 7,
        };
        let o = minimize(
            &mut eval,
            &[4.0, 4.0],
            &[-5.12, -5.12],
            &[5.12, 5.12],
            s,
            &mut |_, _, _, _| true,
        );
        assert!(o.population[0].1 < 1e-3, "{:?}", o.population[0]);
        assert!(o.evals <= 3000);
        // Every member stays in the box.
        for (x, _) in &o.population {
            assert!(x.iter().all(|v| (-5.12..=5.12).contains(v)), "{x:?}");
        }
    }

    /// The same seed gives the same run; the report can stop it after the first population.
    #[test]
    fn deterministic_and_stoppable() {
        let mut eval = |xs: &[Vec<f64>]| xs.iter().map(|x| (x[0] - 0.3).powi(2)).collect();
        let s = Settings {
            population: 6,
            crossover: 0.9,
            max_evals: 60,
            seed: 1,
        };
        let a = minimize(&mut eval, &[0.0], &[-1.0], &[1.0], s, &mut |_, _, _, _| {
            true
        });
        let b = minimize(&mut eval, &[0.0], &[-1.0], &[1.0], s, &mut |_, _, _, _| {
            true
        });
        assert_eq!(a, b);
        let c = minimize(&mut eval, &[0.0], &[-1.0], &[1.0], s, &mut |_, _, _, _| {
            false
        });
        assert_eq!((c.evals, c.generations), (6, 0));
    }
}
