//! Bounded Nelder-Mead maximisation (derivative free).
//!
//! The simplex lives in unbounded coordinates u with x = lo + (hi − lo)·(1 + sin u)/2, so
//! every trial point is inside the box [lo, hi] and a bound is reachable (sin u = ±1)
//! without a penalty. Standard coefficients: reflection 1, expansion 2, contraction ½,
//! shrink ½. The starting simplex and each shrink are evaluated as one batch (the caller
//! may evaluate a batch in parallel).

/// Stopping rules.
#[derive(Debug, Clone, Copy)]
pub struct Settings {
    /// Most objective evaluations.
    pub max_evals: usize,
    /// Stop when every vertex is within this fraction of each box width of the best one...
    pub x_tol: f64,
    /// ...and the values differ by less than this (absolute).
    pub f_tol: f64,
    /// Edge of the starting simplex in u, rad (0.5 moves a centred start by 24 % of the box).
    pub initial_step: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            max_evals: 200,
            x_tol: 1e-3,
            f_tol: 1e-5,
            initial_step: 0.5,
        }
    }
}

/// The box.
#[derive(Debug, Clone, PartialEq)]
pub struct Bounds {
    /// Lower bounds.
    pub lo: Vec<f64>,
    /// Upper bounds (each > its lower bound).
    pub hi: Vec<f64>,
}

impl Bounds {
    fn to_x(&self, u: &[f64]) -> Vec<f64> {
        u.iter()
            .zip(self.lo.iter().zip(&self.hi))
            .map(|(u, (lo, hi))| lo + (hi - lo) * 0.5 * (1.0 + u.sin()))
            .collect()
    }

    fn to_u(&self, x: &[f64]) -> Vec<f64> {
        x.iter()
            .zip(self.lo.iter().zip(&self.hi))
            .map(|(x, (lo, hi))| (2.0 * (x - lo) / (hi - lo) - 1.0).clamp(-1.0, 1.0).asin())
            .collect()
    }
}

/// What a step of the search did (for the printed path).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Move {
    /// A vertex of the starting simplex.
    Start,
    /// Reflection of the worst vertex.
    Reflect,
    /// Expansion beyond the reflection.
    Expand,
    /// Contraction towards the centroid.
    Contract,
    /// Every vertex halfway to the best.
    Shrink,
}

/// The outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// Best point found.
    pub x: Vec<f64>,
    /// Its value.
    pub f: f64,
    /// Evaluations used.
    pub evals: usize,
    /// Whether the tolerances were met (else the evaluation budget ran out).
    pub converged: bool,
}

/// Maximises `f` over the box from `x0` (clamped into it).
///
/// `eval` takes a batch of points and returns their values (non-finite = infeasible,
/// worse than anything finite); `progress` sees each iteration's move and the best so far.
pub fn maximize(
    eval: &mut dyn FnMut(&[Vec<f64>]) -> Vec<f64>,
    x0: &[f64],
    bounds: &Bounds,
    s: Settings,
    progress: &mut dyn FnMut(Move, &[f64], f64),
) -> Outcome {
    let mut objective = Objective {
        eval,
        bounds,
        evals: 0,
    };
    let mut simplex = start_simplex(&bounds.to_u(x0), s.initial_step);
    let mut g = objective.values(&simplex);
    let (x, f) = best(bounds, &simplex, &g);
    progress(Move::Start, &x, f);
    let mut converged = false;
    while objective.evals < s.max_evals {
        sort_by_value(&mut simplex, &mut g);
        if has_converged(bounds, &simplex, &g, &s) {
            converged = true;
            break;
        }
        let mv = iterate(&mut objective, &mut simplex, &mut g);
        let (x, f) = best(bounds, &simplex, &g);
        progress(mv, &x, f);
    }
    let (x, f) = best(bounds, &simplex, &g);
    Outcome {
        x,
        f,
        evals: objective.evals,
        converged,
    }
}

/// The minimised objective g(u) = −f(x(u)), non-finite values as +∞, with its evaluation count.
struct Objective<'a> {
    eval: &'a mut dyn FnMut(&[Vec<f64>]) -> Vec<f64>,
    bounds: &'a Bounds,
    evals: usize,
}

impl Objective<'_> {
    /// g at every point of `us` (one batch).
    fn values(&mut self, us: &[Vec<f64>]) -> Vec<f64> {
        let xs: Vec<Vec<f64>> = us.iter().map(|u| self.bounds.to_x(u)).collect();
        self.evals += xs.len();
        (self.eval)(&xs)
            .into_iter()
            .map(|f| if f.is_finite() { -f } else { f64::INFINITY })
            .collect()
    }

    /// g at one point.
    fn value(&mut self, u: &[f64]) -> f64 {
        self.values(&[u.to_vec()])[0]
    }
}

/// `u0` and one vertex per coordinate, `step` away from it.
fn start_simplex(u0: &[f64], step: f64) -> Vec<Vec<f64>> {
    let mut simplex: Vec<Vec<f64>> = vec![u0.to_vec()];
    for i in 0..u0.len() {
        let mut u = u0.to_vec();
        // Step away from a bound (at sin u = ±1 both signs move inwards; choose the one that
        // does not wrap past the next bound).
        u[i] += if u0[i] > 0.0 { -step } else { step };
        simplex.push(u);
    }
    simplex
}

/// The best vertex (the first of equal ones) as (x, f).
fn best(bounds: &Bounds, simplex: &[Vec<f64>], g: &[f64]) -> (Vec<f64>, f64) {
    let b = (0..g.len()).fold(0, |b, i| if g[i] < g[b] { i } else { b });
    (bounds.to_x(&simplex[b]), -g[b])
}

/// Orders the vertices from best (lowest g) to worst; ties keep their order.
fn sort_by_value(simplex: &mut [Vec<f64>], g: &mut [f64]) {
    let mut order: Vec<usize> = (0..g.len()).collect();
    order.sort_by(|&a, &b| g[a].total_cmp(&g[b]));
    let sorted: Vec<Vec<f64>> = order.iter().map(|&i| simplex[i].clone()).collect();
    let sorted_g: Vec<f64> = order.iter().map(|&i| g[i]).collect();
    simplex.clone_from_slice(&sorted);
    g.copy_from_slice(&sorted_g);
}

/// Every vertex within `x_tol` of each box width of the best one, and the values within
/// `f_tol` (the simplex sorted).
fn has_converged(bounds: &Bounds, simplex: &[Vec<f64>], g: &[f64], s: &Settings) -> bool {
    let n = simplex.len() - 1;
    let xb = bounds.to_x(&simplex[0]);
    let spread_x = simplex[1..].iter().all(|u| {
        bounds
            .to_x(u)
            .iter()
            .zip(&xb)
            .zip(bounds.lo.iter().zip(&bounds.hi))
            .all(|((a, b), (lo, hi))| (a - b).abs() <= s.x_tol * (hi - lo))
    });
    spread_x && (g[n] - g[0]).abs() <= s.f_tol
}

/// One Nelder-Mead iteration on the sorted simplex: reflect, expand or contract the worst
/// vertex, or shrink every vertex halfway to the best.
fn iterate(objective: &mut Objective<'_>, simplex: &mut [Vec<f64>], g: &mut [f64]) -> Move {
    let n = simplex.len() - 1;
    let centroid: Vec<f64> = (0..n)
        .map(|k| simplex[..n].iter().map(|u| u[k]).sum::<f64>() / n as f64)
        .collect();
    let worst = simplex[n].clone();
    let along = |t: f64| -> Vec<f64> {
        (0..n)
            .map(|k| centroid[k] + t * (worst[k] - centroid[k]))
            .collect()
    };
    let r = along(-1.0);
    let gr = objective.value(&r);
    let mut accepted: Option<(Vec<f64>, f64, Move)> = None;
    if gr < g[0] {
        let e = along(-2.0);
        let ge = objective.value(&e);
        accepted = Some(if ge < gr {
            (e, ge, Move::Expand)
        } else {
            (r, gr, Move::Reflect)
        });
    } else if gr < g[n - 1] {
        accepted = Some((r, gr, Move::Reflect));
    } else {
        let (c, outside) = if gr < g[n] {
            (along(-0.5), true)
        } else {
            (along(0.5), false)
        };
        let gc = objective.value(&c);
        if (outside && gc <= gr) || (!outside && gc < g[n]) {
            accepted = Some((c, gc, Move::Contract));
        }
    }
    match accepted {
        Some((u, gu, mv)) => {
            simplex[n] = u;
            g[n] = gu;
            mv
        }
        None => {
            let best = simplex[0].clone();
            for u in simplex.iter_mut().skip(1) {
                for (uk, bk) in u.iter_mut().zip(&best) {
                    *uk = bk + 0.5 * (*uk - bk);
                }
            }
            let fresh = objective.values(&simplex[1..]);
            g[1..].copy_from_slice(&fresh);
            Move::Shrink
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(f: impl Fn(&[f64]) -> f64, x0: &[f64], b: &Bounds) -> Outcome {
        let mut eval = |xs: &[Vec<f64>]| xs.iter().map(|x| f(x)).collect::<Vec<_>>();
        let s = Settings {
            max_evals: 2000,
            x_tol: 1e-6,
            f_tol: 1e-12,
            initial_step: 0.5,
        };
        maximize(&mut eval, x0, b, s, &mut |_, _, _| {})
    }

    /// f = −(x − 0.3)² − 2(y + 1)²: interior maximum 0 at (0.3, −1).
    #[test]
    fn finds_interior_maximum() {
        let b = Bounds {
            lo: vec![-2.0, -3.0],
            hi: vec![2.0, 3.0],
        };
        let o = run(
            |x| -(x[0] - 0.3).powi(2) - 2.0 * (x[1] + 1.0).powi(2),
            &[1.5, 2.0],
            &b,
        );
        assert!(o.converged);
        assert!(
            (o.x[0] - 0.3).abs() < 1e-4 && (o.x[1] + 1.0).abs() < 1e-4,
            "{o:?}"
        );
        assert!(o.f > -1e-8);
    }

    /// f = x + y on [0, 1]²: the maximum is the corner (1, 1), reached exactly through the
    /// sin transform, never outside the box.
    #[test]
    fn finds_maximum_on_the_bound_and_stays_inside() {
        let b = Bounds {
            lo: vec![0.0, 0.0],
            hi: vec![1.0, 1.0],
        };
        let mut worst_outside = 0.0f64;
        let f = |x: &[f64]| x[0] + x[1];
        let mut eval = |xs: &[Vec<f64>]| {
            for x in xs {
                for v in x {
                    worst_outside = worst_outside.max(-v).max(v - 1.0);
                }
            }
            xs.iter().map(|x| f(x)).collect::<Vec<_>>()
        };
        let o = maximize(
            &mut eval,
            &[0.2, 0.4],
            &b,
            Settings::default(),
            &mut |_, _, _| {},
        );
        assert!(
            worst_outside <= 0.0,
            "a trial point left the box by {worst_outside}"
        );
        assert!(o.f > 2.0 - 1e-4, "{o:?}");
    }

    /// Rosenbrock in 3-D, maximised as −f: maximum at (1, 1, 1) inside [−2, 2]³.
    #[test]
    fn rosenbrock_3d() {
        let b = Bounds {
            lo: vec![-2.0; 3],
            hi: vec![2.0; 3],
        };
        let rosen = |x: &[f64]| {
            -(0..2)
                .map(|i| 100.0 * (x[i + 1] - x[i] * x[i]).powi(2) + (1.0 - x[i]).powi(2))
                .sum::<f64>()
        };
        let o = run(rosen, &[-1.0, 0.5, 0.0], &b);
        assert!(o.x.iter().all(|v| (v - 1.0).abs() < 1e-3), "{o:?}");
    }

    /// Infeasible (NaN) points are avoided: f = x on [0, 1] but NaN above 0.7.
    #[test]
    fn avoids_infeasible_points() {
        let b = Bounds {
            lo: vec![0.0],
            hi: vec![1.0],
        };
        let o = run(|x| if x[0] > 0.7 { f64::NAN } else { x[0] }, &[0.1], &b);
        assert!(o.x[0] <= 0.7 && o.x[0] > 0.69, "{o:?}");
    }
}
