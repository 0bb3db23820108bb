//! A cubic-spline path through waypoints, driven at a constant speed.

use super::{Field, ReferenceField, ScenarioError};
use crate::trajectory::Trajectory;
use crate::{Accepted, Pose, Real, TargetState};
use std::vec::Vec;

/// A natural cubic spline through waypoints, parameterized by chord length and traversed at a
/// constant `speed` (m/s) by arc length; the target stops at the last waypoint.
///
/// ```
/// use waylay_core::{sim::SplinePath, trajectory::Trajectory};
/// let p = SplinePath::new(vec![(0.0_f64, 0.0), (5.0, 0.0), (10.0, 0.0)], 2.0).unwrap();
/// let s = p.sample(1.0);
/// assert!((s.pose.x - 2.0).abs() < 1e-9 && s.w.abs() < 1e-9);
/// assert_eq!(p.sample(100.0).v, 0.0); // stopped at the end
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct SplinePath<T> {
    points: Vec<(T, T)>,
    /// Chord-length knots.
    u: Vec<T>,
    /// Second derivatives of x and y at the knots.
    mx: Vec<T>,
    my: Vec<T>,
    /// Arc-length table: (u, s) pairs.
    table: Vec<(T, T)>,
    speed: T,
}

const SUBDIVISIONS: usize = 32;

impl<T: Real> SplinePath<T> {
    /// A path through `points` (m), at least two, consecutive ones distinct, at `speed` (m/s, > 0).
    pub fn new(points: Vec<(T, T)>, speed: T) -> Result<Self, ScenarioError> {
        if points.len() < 2 {
            return Err(ScenarioError::new(
                Field::Reference(ReferenceField::Waypoints(None)),
                points.len(),
                "at least 2 waypoints",
            ));
        }
        if !Accepted::Magnitude.contains(speed.to_f64()) {
            let accepted = format!("{} (m/s)", Accepted::Magnitude);
            return Err(ScenarioError::new(Field::Reference(ReferenceField::Speed), speed, accepted));
        }
        for (i, p) in points.iter().enumerate() {
            let field = Field::Reference(ReferenceField::Waypoints(Some(i)));
            super::error::signed_magnitudes(field, &[p.0.to_f64(), p.1.to_f64()])?;
        }
        let mut u = Vec::with_capacity(points.len());
        let mut acc = T::ZERO;
        u.push(acc);
        for (i, w) in points.windows(2).enumerate() {
            if let [a, b] = w {
                let d = (b.0 - a.0).hypot(b.1 - a.1);
                if !(d > T::ZERO) {
                    return Err(ScenarioError::new(
                        Field::Reference(ReferenceField::Waypoints(Some(i + 1))),
                        super::error::listed(&[b.0.to_f64(), b.1.to_f64()]),
                        "a point distinct from the one before",
                    ));
                }
                acc += d;
                u.push(acc);
            }
        }
        let xs: Vec<T> = points.iter().map(|p| p.0).collect();
        let ys: Vec<T> = points.iter().map(|p| p.1).collect();
        let mx = natural_second_derivatives(&u, &xs);
        let my = natural_second_derivatives(&u, &ys);
        let mut path = Self { points, u, mx, my, table: Vec::new(), speed };
        path.build_table();
        Ok(path)
    }

    /// Total arc length (m).
    pub fn length(&self) -> T {
        self.table.last().map_or(T::ZERO, |e| e.1)
    }

    fn segment(&self, u: T) -> usize {
        let n = self.u.len().saturating_sub(2);
        self.u.partition_point(|&k| k <= u).saturating_sub(1).min(n)
    }

    /// Position, first and second derivatives with respect to `u`.
    fn eval(&self, u: T) -> [(T, T); 3] {
        let i = self.segment(u);
        let get = |v: &Vec<T>, j: usize| v.get(j).copied().unwrap_or(T::ZERO);
        let (u0, u1) = (get(&self.u, i), get(&self.u, i + 1));
        let h = u1 - u0;
        let a = (u1 - u) / h;
        let b = (u - u0) / h;
        let six = T::lit(6.0);
        let one = |m: &Vec<T>, vals: &dyn Fn(usize) -> T| {
            let (m0, m1) = (get(m, i), get(m, i + 1));
            let (p0, p1) = (vals(i), vals(i + 1));
            let f = a * p0 + b * p1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / six;
            let d1 = (p1 - p0) / h
                + (-(T::lit(3.0) * a * a - T::ONE) * m0 + (T::lit(3.0) * b * b - T::ONE) * m1) * h / six;
            let d2 = a * m0 + b * m1;
            (f, d1, d2)
        };
        let px = |j: usize| self.points.get(j).map_or(T::ZERO, |p| p.0);
        let py = |j: usize| self.points.get(j).map_or(T::ZERO, |p| p.1);
        let (x, dx, ddx) = one(&self.mx, &px);
        let (y, dy, ddy) = one(&self.my, &py);
        [(x, y), (dx, dy), (ddx, ddy)]
    }

    fn speed_u(&self, u: T) -> T {
        let [_, (dx, dy), _] = self.eval(u);
        dx.hypot(dy)
    }

    /// Arc length from `a` to `b` by three-point Gauss-Legendre.
    fn arc(&self, a: T, b: T) -> T {
        let mid = (a + b) * T::HALF;
        let half = (b - a) * T::HALF;
        let r = T::lit(0.6).sqrt();
        let w0 = T::lit(8.0 / 9.0);
        let w1 = T::lit(5.0 / 9.0);
        half * (w0 * self.speed_u(mid) + w1 * (self.speed_u(mid - r * half) + self.speed_u(mid + r * half)))
    }

    fn build_table(&mut self) {
        let mut table = Vec::with_capacity((self.u.len() - 1) * SUBDIVISIONS + 1);
        let mut s = T::ZERO;
        table.push((T::ZERO, T::ZERO));
        for w in self.u.windows(2) {
            if let [u0, u1] = *w {
                for j in 0..SUBDIVISIONS {
                    let a = u0 + (u1 - u0) * T::lit(j as f64 / SUBDIVISIONS as f64);
                    let b = u0 + (u1 - u0) * T::lit((j + 1) as f64 / SUBDIVISIONS as f64);
                    s += self.arc(a, b);
                    table.push((b, s));
                }
            }
        }
        self.table = table;
    }

    /// The chord parameter at arc length `s` (Newton from the table).
    fn param_at(&self, s: T) -> T {
        let j = self.table.partition_point(|e| e.1 <= s).saturating_sub(1);
        let (Some(&(ua, sa)), Some(&(ub, sb))) = (self.table.get(j), self.table.get(j + 1)) else {
            return self.table.last().map_or(T::ZERO, |e| e.0);
        };
        let mut u = ua + (ub - ua) * (s - sa) / (sb - sa);
        for _ in 0..4 {
            let sp = self.speed_u(u);
            if !(sp > T::ZERO) {
                break;
            }
            u = (u - (sa + self.arc(ua, u) - s) / sp).clamp_to(ua, ub);
        }
        u
    }
}

/// Second derivatives of the natural cubic spline through `(u_i, f_i)` (Thomas algorithm).
fn natural_second_derivatives<T: Real>(u: &[T], f: &[T]) -> Vec<T> {
    let n = u.len();
    let mut m = std::vec![T::ZERO; n];
    if n < 3 {
        return m;
    }
    let get = |v: &[T], i: usize| v.get(i).copied().unwrap_or(T::ZERO);
    // Interior equations i = 1..n-2: h_{i-1} m_{i-1} + 2 (h_{i-1} + h_i) m_i + h_i m_{i+1} = r_i.
    let mut c_prime = std::vec![T::ZERO; n];
    let mut d_prime = std::vec![T::ZERO; n];
    for i in 1..n - 1 {
        let h0 = get(u, i) - get(u, i - 1);
        let h1 = get(u, i + 1) - get(u, i);
        let r = T::lit(6.0) * ((get(f, i + 1) - get(f, i)) / h1 - (get(f, i) - get(f, i - 1)) / h0);
        let diag = T::TWO * (h0 + h1) - h0 * get(&c_prime, i - 1);
        if let Some(c) = c_prime.get_mut(i) {
            *c = h1 / diag;
        }
        let d = (r - h0 * get(&d_prime, i - 1)) / diag;
        if let Some(slot) = d_prime.get_mut(i) {
            *slot = d;
        }
    }
    for i in (1..n - 1).rev() {
        let next = get(&m, i + 1);
        if let Some(slot) = m.get_mut(i) {
            *slot = get(&d_prime, i) - get(&c_prime, i) * next;
        }
    }
    m
}

impl<T: Real> Trajectory<T> for SplinePath<T> {
    fn sample(&self, t: T) -> TargetState<T> {
        let total = self.length();
        let s = self.speed * t.max(T::ZERO);
        let (u, v) = if s >= total {
            (self.u.last().copied().unwrap_or(T::ZERO), T::ZERO)
        } else {
            (self.param_at(s), self.speed)
        };
        let [(x, y), (dx, dy), (ddx, ddy)] = self.eval(u);
        let sp = dx.hypot(dy);
        let theta = dy.atan2(dx);
        let curvature = if sp > T::ZERO { (dx * ddy - dy * ddx) / (sp * sp * sp) } else { T::ZERO };
        TargetState { pose: Pose::new(x, y, theta), v, w: v * curvature, accel: T::ZERO }
    }
}
