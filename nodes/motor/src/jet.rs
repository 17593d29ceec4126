//! Second-order forward-mode jets: a value with its first and second derivative with respect
//! to one scalar (here the crank angle λ).
//!
//! Every operation applies the chain rule exactly, so a loop closure written with jets yields
//! ∂γ/∂λ and ∂²γ/∂λ² to rounding, without finite differences.

use std::ops::{Add, Mul, Neg, Sub};

/// f(λ), f′(λ), f″(λ) at one λ.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Jet {
    /// Value f.
    pub v: f64,
    /// First derivative f′.
    pub d: f64,
    /// Second derivative f″.
    pub dd: f64,
}

impl Jet {
    /// A constant (zero derivatives).
    pub const fn constant(v: f64) -> Self {
        Self { v, d: 0.0, dd: 0.0 }
    }

    /// The independent variable itself at `v` (f′ = 1).
    pub const fn variable(v: f64) -> Self {
        Self { v, d: 1.0, dd: 0.0 }
    }

    /// Applies a scalar function with derivatives `f0, f1, f2` at `self.v` (chain rule).
    fn chain(self, f0: f64, f1: f64, f2: f64) -> Self {
        Self {
            v: f0,
            d: f1 * self.d,
            dd: f2 * self.d * self.d + f1 * self.dd,
        }
    }

    /// `self · k` for a constant k.
    pub fn scale(self, k: f64) -> Self {
        Self {
            v: self.v * k,
            d: self.d * k,
            dd: self.dd * k,
        }
    }

    /// `self + k` for a constant k.
    pub fn offset(self, k: f64) -> Self {
        Self {
            v: self.v + k,
            ..self
        }
    }

    /// (sin, cos) of the jet.
    pub fn sin_cos(self) -> (Self, Self) {
        let (s, c) = self.v.sin_cos();
        (self.chain(s, c, -s), self.chain(c, -s, -c))
    }

    /// Square root (for a positive value).
    pub fn sqrt(self) -> Self {
        let r = self.v.sqrt();
        let f1 = 0.5 / r;
        self.chain(r, f1, -0.5 * f1 / self.v)
    }

    /// 1 / self.
    pub fn recip(self) -> Self {
        let r = 1.0 / self.v;
        self.chain(r, -r * r, 2.0 * r * r * r)
    }

    /// arccos, for |value| < 1.
    pub fn acos(self) -> Self {
        let one_m = 1.0 - self.v * self.v;
        let s = one_m.sqrt();
        self.chain(self.v.acos(), -1.0 / s, -self.v / (one_m * s))
    }

    /// Four-quadrant angle of the vector (x, y) = (`x`, `self`), as `f64::atan2`.
    pub fn atan2(self, x: Jet) -> Self {
        let y = self;
        let r2 = x.v * x.v + y.v * y.v;
        // θ′ = (x y′ − y x′) / r², θ″ = (x y″ − y x″) / r² − θ′ · (r²)′ / r².
        let num = x.v * y.d - y.v * x.d;
        let d = num / r2;
        let dr2 = 2.0 * (x.v * x.d + y.v * y.d);
        let dd = (x.v * y.dd - y.v * x.dd) / r2 - d * dr2 / r2;
        Self {
            v: y.v.atan2(x.v),
            d,
            dd,
        }
    }
}

impl Add for Jet {
    type Output = Jet;
    fn add(self, o: Jet) -> Jet {
        Jet {
            v: self.v + o.v,
            d: self.d + o.d,
            dd: self.dd + o.dd,
        }
    }
}

impl Sub for Jet {
    type Output = Jet;
    fn sub(self, o: Jet) -> Jet {
        Jet {
            v: self.v - o.v,
            d: self.d - o.d,
            dd: self.dd - o.dd,
        }
    }
}

impl Neg for Jet {
    type Output = Jet;
    fn neg(self) -> Jet {
        self.scale(-1.0)
    }
}

impl Mul for Jet {
    type Output = Jet;
    fn mul(self, o: Jet) -> Jet {
        Jet {
            v: self.v * o.v,
            d: self.d * o.v + self.v * o.d,
            dd: self.dd * o.v + 2.0 * self.d * o.d + self.v * o.dd,
        }
    }
}

/// A point or vector of the flapping plane whose coordinates are jets in λ.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Jet2 {
    /// Spanwise-outboard coordinate, m.
    pub x: Jet,
    /// Upward coordinate, m.
    pub y: Jet,
}

impl Jet2 {
    /// A fixed point.
    pub const fn constant(x: f64, y: f64) -> Self {
        Self {
            x: Jet::constant(x),
            y: Jet::constant(y),
        }
    }

    /// `len · (cos θ, sin θ)`.
    pub fn polar(len: f64, theta: Jet) -> Self {
        let (s, c) = theta.sin_cos();
        Self {
            x: c.scale(len),
            y: s.scale(len),
        }
    }

    /// Squared length.
    pub fn norm2(self) -> Jet {
        self.x * self.x + self.y * self.y
    }

    /// Dot product of the first derivatives: p′·q′.
    pub fn dot_d(self, o: Jet2) -> f64 {
        self.x.d * o.x.d + self.y.d * o.y.d
    }

    /// p″·q′ + p′·q″: derivative of the product of first derivatives, `d(p′·q′)/dλ`.
    pub fn dot_d_rate(self, o: Jet2) -> f64 {
        self.x.dd * o.x.d + self.y.dd * o.y.d + self.x.d * o.x.dd + self.y.d * o.y.dd
    }
}

impl Add for Jet2 {
    type Output = Jet2;
    fn add(self, o: Jet2) -> Jet2 {
        Jet2 {
            x: self.x + o.x,
            y: self.y + o.y,
        }
    }
}

impl Sub for Jet2 {
    type Output = Jet2;
    fn sub(self, o: Jet2) -> Jet2 {
        Jet2 {
            x: self.x - o.x,
            y: self.y - o.y,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// f(λ) = atan2(sin 2λ + 3, λ² + 1)·acos(0.3 cos λ)/sqrt(2 + λ) combines every operation;
    /// its first and second derivatives must match central differences
    /// f′ ≈ (f(λ+ε) − f(λ−ε))/2ε, f″ ≈ (f(λ+ε) − 2f(λ) + f(λ−ε))/ε², whose truncation errors are
    /// ε²·f‴/6 and ε²·f⁗/12, and rounding errors O(u/ε) and O(u/ε²): with ε = 1e-4 for both
    /// (f⁗ reaches ~30 here), both are below 1e-7 for f′ and 1e-6 for f″ of this O(1) function.
    #[test]
    fn derivatives_match_central_differences() {
        let f = |l: Jet| {
            let (s2, _) = l.scale(2.0).sin_cos();
            let (_, c) = l.sin_cos();
            let y = s2.offset(3.0);
            let x = (l * l).offset(1.0);
            y.atan2(x) * c.scale(0.3).acos() * l.offset(2.0).sqrt().recip()
        };
        for &l0 in &[-1.3, 0.2, 0.9, 2.5] {
            let j = f(Jet::variable(l0));
            let v = |l: f64| f(Jet::constant(l)).v;
            let e1 = 1e-4;
            let d_fd = (v(l0 + e1) - v(l0 - e1)) / (2.0 * e1);
            let e2 = 1e-4;
            let dd_fd = (v(l0 + e2) - 2.0 * v(l0) + v(l0 - e2)) / (e2 * e2);
            assert!((j.d - d_fd).abs() < 1e-7, "{l0}: {} vs {d_fd}", j.d);
            assert!((j.dd - dd_fd).abs() < 1e-6, "{l0}: {} vs {dd_fd}", j.dd);
        }
    }
}
