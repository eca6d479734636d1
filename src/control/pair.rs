//! The posterior of the pair `(a_max, ν)` for a mass known only to a range
//! (docs/design.md section 11): the geometry and the moments behind the
//! adaptive estimate of [`super::posterior`] when `mass_min < mass_max`.
//!
//! **Coordinates.** With `a_max` relative to the told one, `ρ = a/a_told`,
//! and `τ = ρ·ν`, a moving step's velocity change is linear in the pair:
//! `Δv = a_told·h·(ρ·ū − τ·f̄)`, `ū` the step's mean command (behind a
//! drive chain the mean force that reached the body), `f̄` the mean
//! friction shape. The readings of a motion segment therefore give a
//! Gaussian likelihood of `θ = (ρ, τ)`, `exp(−Q(θ)/2)` with a quadratic
//! form `Q` (the segment's starting velocity integrated out), and the
//! support box `[ρ−, ρ+] × [ν−, ν+]` is in these coordinates the
//! quadrilateral `Π` between the lines `τ = ν−·ρ` and `τ = ν+·ρ`.
//!
//! **What one command shows.** While a segment's steps all have the same
//! `ū` and `f̄` (a Coulomb axis accelerating with `u = +1`) only `ρ·ū − τ·f̄`
//! is seen: `Q` is flat along a line, the *ridge*, and a heavier load reads
//! as more friction. `Q` is kept in its eigen-form
//! `Σ λ_k (e_k·θ − μ_k)²`, and a direction whose information cannot be told
//! from rounding (`λ_k` below `1e-12` of the largest, or changing `Q` by
//! less than `1e-2` across `Π`) is dropped: flat.
//!
//! **The credible set** `C = {θ ∈ Π : Q(θ) − min_Π Q <= z²}`, `z` the
//! standard normal quantile of the credibility: the pairs of the box whose
//! likelihood is within `e^{−z²/2}` of the box's best. In a direction with
//! information it is the `z`-sigma bound, along a ridge the whole segment
//! of the ridge inside the box. Its *lowest* point (the smallest `ρ`, the
//! heaviest mass; of those the smallest `τ`) is where the law runs for
//! `minimax_no_overshoot`: on a ridge `ρ·ū − τ·f̄ = c` it has the smallest
//! braking deceleration `ρ + τ` of the set, and it predicts any step with
//! `u <= ū` at least as fast as every other pair of the set does, so the
//! body is never ahead of the model. The extremes are exact: `C` is a
//! polygon clipped by a strip (no or one direction of information) or by
//! an ellipse, and the extreme of a linear function over it lies at a
//! vertex, at the ellipse's own extreme, or where an edge meets the
//! ellipse.
//!
//! **Moments.** The posterior is the prior (the mass uniform on its
//! support, the level's density `h`) times the likelihood, on `Π`; its
//! means and standard deviations of `ν` and of the mass are a
//! Gauss–Legendre product rule (10 × 10 nodes) in the eigen-coordinates,
//! over the window `±4` standard deviations along each direction with
//! information, intersected with `Π` chord by chord.

use serde::{Deserialize, Serialize};

use crate::density::{Density, std_normal_cdf, std_normal_pdf, std_normal_sf};

/// Nodes of the 10-point Gauss–Legendre rule on `[−1, 1]`.
const GL_X: [f64; 10] = [
    0.973_906_528_517_171_7,
    0.865_063_366_688_984_5,
    0.679_409_568_299_024_4,
    0.433_395_394_129_247_16,
    0.148_874_338_981_631_22,
    -0.148_874_338_981_631_22,
    -0.433_395_394_129_247_16,
    -0.679_409_568_299_024_4,
    -0.865_063_366_688_984_5,
    -0.973_906_528_517_171_7,
];
/// Weights of the 10-point Gauss–Legendre rule.
const GL_W: [f64; 10] = [
    0.066_671_344_308_688_03,
    0.149_451_349_150_580_53,
    0.219_086_362_515_982_07,
    0.269_266_719_309_996_24,
    0.295_524_224_714_752_9,
    0.295_524_224_714_752_9,
    0.269_266_719_309_996_24,
    0.219_086_362_515_982_07,
    0.149_451_349_150_580_53,
    0.066_671_344_308_688_03,
];
/// The moments' window: this many standard deviations each side.
const WINDOW: f64 = 4.0;
/// A direction whose window is at most this share of the box's extent is
/// narrow: the prior is constant across it.
const NARROW: f64 = 0.05;
/// A direction whose information is below this share of the largest is
/// rounding, not evidence.
const ROUNDING: f64 = 1e-12;
/// A direction that changes `Q` by less than this across the box is flat.
const FLAT: f64 = 1e-2;

/// A point `(ρ, τ)`.
pub type Point = (f64, f64);

/// The support box in pair coordinates: `ρ ∈ [ρ−, ρ+]`, `ν ∈ [ν−, ν+]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PairBox {
    /// `[ρ−, ρ+] = [a−/a_told, a+/a_told]`.
    pub rho: (f64, f64),
    /// `[ν−, ν+]`.
    pub nu: (f64, f64),
}

impl PairBox {
    /// The quadrilateral `Π` in `(ρ, τ)`, counter-clockwise.
    fn polygon(&self) -> Polygon {
        let ((r0, r1), (n0, n1)) = (self.rho, self.nu);
        Polygon::new(&[(r0, r0 * n0), (r1, r1 * n0), (r1, r1 * n1), (r0, r0 * n1)])
    }
}

/// A convex polygon of at most eight vertices.
#[derive(Debug, Clone, Copy)]
struct Polygon {
    v: [Point; 8],
    n: usize,
}

impl Polygon {
    fn new(points: &[Point]) -> Self {
        let mut v = [(0.0, 0.0); 8];
        v[..points.len()].copy_from_slice(points);
        Self { v, n: points.len() }
    }

    fn vertices(&self) -> &[Point] {
        &self.v[..self.n]
    }

    fn edges(&self) -> impl Iterator<Item = (Point, Point)> + '_ {
        (0..self.n).map(|i| (self.v[i], self.v[(i + 1) % self.n]))
    }

    /// The part with `d·θ <= c` (Sutherland–Hodgman).
    fn clip(&self, d: Point, c: f64) -> Self {
        let side = |p: Point| d.0 * p.0 + d.1 * p.1 - c;
        let mut out = Self {
            v: [(0.0, 0.0); 8],
            n: 0,
        };
        let mut push = |p: Point| {
            if out.n < 8 {
                out.v[out.n] = p;
                out.n += 1;
            }
        };
        for (p, q) in self.edges() {
            let (sp, sq) = (side(p), side(q));
            if sp <= 0.0 {
                push(p);
            }
            if (sp < 0.0 && sq > 0.0) || (sp > 0.0 && sq < 0.0) {
                let t = sp / (sp - sq);
                push((p.0 + t * (q.0 - p.0), p.1 + t * (q.1 - p.1)));
            }
        }
        out
    }

    /// The range of `d·θ` over the vertices.
    fn range(&self, d: Point) -> (f64, f64) {
        self.vertices()
            .iter()
            .map(|p| d.0 * p.0 + d.1 * p.1)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
                (lo.min(x), hi.max(x))
            })
    }

    /// `true` when `p` lies inside or on the boundary (counter-clockwise).
    fn contains(&self, p: Point) -> bool {
        self.edges().all(|(a, b)| {
            let cross = (b.0 - a.0) * (p.1 - a.1) - (b.1 - a.1) * (p.0 - a.0);
            cross >= -1e-14 * (1.0 + a.0.abs() + a.1.abs())
        })
    }
}

/// The lexicographic order of the extremes: `ρ`, then `τ`.
fn lex_less(a: Point, b: Point) -> bool {
    a.0 < b.0 || (a.0 == b.0 && a.1 < b.1)
}

/// The likelihood's quadratic form `Q(θ) = Σ λ_k (e_k·θ − μ_k)²` (up to a
/// constant), the directions with information only.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quadratic {
    /// `(λ_k, e_k, μ_k)`, the strongest first.
    terms: [(f64, Point, f64); 2],
    /// How many of them carry information (0, 1 or 2).
    rank: usize,
}

impl Quadratic {
    /// From the information matrix `[[m_rr, m_rt], [m_rt, m_tt]]` and
    /// vector `l` of `θ` (`Q = θᵀMθ − 2lᵀθ`), the directions that do not
    /// change `Q` by [`FLAT`] across `b` dropped.
    pub fn new(m_rr: f64, m_rt: f64, m_tt: f64, l: Point, b: &PairBox) -> Self {
        let none = Self {
            terms: [(0.0, (1.0, 0.0), 0.0), (0.0, (0.0, 1.0), 0.0)],
            rank: 0,
        };
        if !(m_rr.is_finite() && m_rt.is_finite() && m_tt.is_finite()) {
            return none;
        }
        let (mean, half) = (0.5 * (m_rr + m_tt), 0.5 * (m_rr - m_tt));
        let root = half.hypot(m_rt);
        let l1 = mean + root;
        if l1 <= 0.0 {
            return none;
        }
        // λ2 from the determinant: no cancellation against λ1
        let l2 = ((m_rr * m_tt - m_rt * m_rt) / l1).max(0.0);
        // the eigenvector of λ1 from the better-conditioned row
        let e1 = if half >= 0.0 {
            unit((l1 - m_tt, m_rt))
        } else {
            unit((m_rt, l1 - m_rr))
        };
        let e2 = (-e1.1, e1.0);
        let poly = b.polygon();
        let mut terms = none.terms;
        let mut rank = 0;
        for (lambda, e) in [(l1, e1), (l2, e2)] {
            let (lo, hi) = poly.range(e);
            let extent = hi - lo;
            if lambda > ROUNDING * l1 && lambda * extent * extent >= FLAT {
                let mu = (e.0 * l.0 + e.1 * l.1) / lambda;
                terms[rank] = (lambda, e, mu);
                rank += 1;
            }
        }
        // the directions without information complete the basis
        if rank == 1 {
            let e = terms[0].1;
            terms[1] = (0.0, (-e.1, e.0), 0.0);
        }
        Self { terms, rank }
    }

    /// The directions with information.
    pub fn rank(&self) -> usize {
        self.rank
    }

    /// `Q(θ)` (up to the constant), as a sum of squares.
    pub fn at(&self, p: Point) -> f64 {
        self.terms[..self.rank]
            .iter()
            .map(|&(l, e, mu)| {
                let d = e.0 * p.0 + e.1 * p.1 - mu;
                l * d * d
            })
            .sum()
    }

    /// `Q` along the segment `a → b`, `a + t·d`: the direction `d` and the
    /// coefficients of `Q(t) − Q(0) = 2·num·t + den·t²`.
    fn along(&self, a: Point, b: Point) -> (Point, f64, f64) {
        let d = (b.0 - a.0, b.1 - a.1);
        let (mut num, mut den) = (0.0, 0.0);
        for &(l, e, mu) in &self.terms[..self.rank] {
            let s0 = e.0 * a.0 + e.1 * a.1 - mu;
            let ds = e.0 * d.0 + e.1 * d.1;
            num += l * s0 * ds;
            den += l * ds * ds;
        }
        (d, num, den)
    }

    /// The smallest `Q` on the segment `a → b` and where.
    fn min_on(&self, a: Point, b: Point) -> (f64, Point) {
        let (d, num, den) = self.along(a, b);
        let t = if den > 0.0 {
            (-num / den).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let p = (a.0 + t * d.0, a.1 + t * d.1);
        (self.at(p), p)
    }

    /// Where `Q` equals `r` on the segment `a → b` (up to two points).
    fn crossings(&self, a: Point, b: Point, r: f64) -> [Option<Point>; 2] {
        let (d, num, den) = self.along(a, b);
        if den.is_nan() || den <= 0.0 {
            return [None, None];
        }
        // Q(t) = den·(t − t*)² + Q(t*), Q(t*) as a sum of squares
        let ts = -num / den;
        let q_star = self.at((a.0 + ts * d.0, a.1 + ts * d.1));
        if q_star > r {
            return [None, None];
        }
        let w = ((r - q_star) / den).sqrt();
        let at = |t: f64| {
            (0.0..=1.0)
                .contains(&t)
                .then_some((a.0 + t * d.0, a.1 + t * d.1))
        };
        [at(ts - w), at(ts + w)]
    }

    /// The smallest `Q` on the polygon and where.
    fn min_over(&self, poly: &Polygon) -> (f64, Point) {
        let centre = self.centre(poly);
        if let Some(c) = centre.filter(|&c| poly.contains(c)) {
            return (self.at(c), c);
        }
        poly.edges()
            .map(|(a, b)| self.min_on(a, b))
            .fold((f64::INFINITY, poly.v[0]), |best, x| {
                if x.0 < best.0 { x } else { best }
            })
    }

    /// The unconstrained minimiser (rank 2), or for rank 1 the point of the
    /// ridge nearest the polygon's centroid; `None` for rank 0.
    fn centre(&self, poly: &Polygon) -> Option<Point> {
        let [(_, e1, m1), (_, e2, m2)] = self.terms;
        match self.rank {
            0 => None,
            1 => {
                let vs = poly.vertices();
                let k = vs.len() as f64;
                let g = vs
                    .iter()
                    .fold((0.0, 0.0), |s, p| (s.0 + p.0 / k, s.1 + p.1 / k));
                let s2 = e2.0 * g.0 + e2.1 * g.1;
                Some((m1 * e1.0 + s2 * e2.0, m1 * e1.1 + s2 * e2.1))
            }
            _ => Some((m1 * e1.0 + m2 * e2.0, m1 * e1.1 + m2 * e2.1)),
        }
    }
}

/// A unit vector along `v` (the `ρ` axis for a zero vector).
fn unit(v: Point) -> Point {
    let n = v.0.hypot(v.1);
    if n > 0.0 {
        (v.0 / n, v.1 / n)
    } else {
        (1.0, 0.0)
    }
}

/// The credible set `C` of `q` on the box for `z`, and `min_Π Q` with its
/// point (the best fit inside the box).
pub struct Credible {
    q: Quadratic,
    poly: Polygon,
    /// `min_Π Q`.
    pub q_min: f64,
    /// Where the box's best fit lies.
    pub fit: Point,
    /// `min_Π Q + z²`.
    level: f64,
}

impl Credible {
    /// `C` for the quadratic `q` on `b`, `z > 0`.
    pub fn new(q: Quadratic, b: &PairBox, z: f64) -> Self {
        let poly = b.polygon();
        let (q_min, fit) = match q.rank {
            0 => {
                let vs = poly.vertices();
                let k = vs.len() as f64;
                let g = vs
                    .iter()
                    .fold((0.0, 0.0), |s, p| (s.0 + p.0 / k, s.1 + p.1 / k));
                (0.0, g)
            }
            _ => q.min_over(&poly),
        };
        Self {
            q,
            poly,
            q_min,
            fit,
            level: q_min + z * z,
        }
    }

    /// The lowest (`sign = 1`: smallest `ρ`, then smallest `τ`) or the
    /// highest (`sign = −1`) point of `C`.
    pub fn extreme(&self, sign: f64) -> Point {
        let (lo, hi) = self.extremes();
        if sign > 0.0 { lo } else { hi }
    }

    /// The lowest and the highest point of `C` (see
    /// [`extreme`](Self::extreme)), from one pass over the candidates.
    pub fn extremes(&self) -> (Point, Point) {
        let mut found: Option<(Point, Point)> = None;
        let mut take = |p: Point| {
            found = Some(match found {
                None => (p, p),
                Some((lo, hi)) => (
                    if lex_less(p, lo) { p } else { lo },
                    if lex_less(hi, p) { p } else { hi },
                ),
            });
        };
        let q = &self.q;
        match q.rank {
            0 => self.poly.vertices().iter().for_each(|&p| take(p)),
            1 => self
                .strip(&self.poly, 0)
                .vertices()
                .iter()
                .for_each(|&p| take(p)),
            _ => {
                for sign in [1.0, -1.0] {
                    if let Some(p) = self
                        .ellipse_extreme(sign)
                        .filter(|&p| self.poly.contains(p))
                    {
                        take(p);
                    }
                }
                for (a, b) in self.poly.edges() {
                    if q.at(a) <= self.level {
                        take(a);
                    }
                    for p in q.crossings(a, b, self.level).into_iter().flatten() {
                        take(p);
                    }
                }
            }
        }
        found.unwrap_or((self.fit, self.fit))
    }

    /// `poly` clipped to the strip where the term `k` alone keeps `Q`
    /// within the level.
    fn strip(&self, poly: &Polygon, k: usize) -> Polygon {
        let (l, e, mu) = self.q.terms[k];
        let r = (self.level / l).sqrt();
        poly.clip(e, mu + r).clip((-e.0, -e.1), -(mu - r))
    }

    /// The extreme in `ρ` (smallest for `sign = 1`) of the ellipse `Q <= level`.
    fn ellipse_extreme(&self, sign: f64) -> Option<Point> {
        let [(l1, e1, m1), (l2, e2, m2)] = self.q.terms;
        // minimise sign·ρ = sign·(s1 e1.0 + s2 e2.0) on Σ λ (s − μ)² <= R
        let (c1, c2) = (sign * e1.0, sign * e2.0);
        let norm = (c1 * c1 / l1 + c2 * c2 / l2).sqrt();
        if norm.is_nan() || norm <= 0.0 {
            return None;
        }
        let r = self.level.sqrt() / norm;
        let (s1, s2) = (m1 - r * c1 / l1, m2 - r * c2 / l2);
        Some((s1 * e1.0 + s2 * e2.0, s1 * e1.1 + s2 * e2.1))
    }

    /// The posterior moments of the level and of the mass relative to the
    /// told one (`a_told/a = 1/ρ`), and the mean of `ρ`, for the level's
    /// prior `prior` and the mass uniform on its support.
    pub fn moments(&self, prior: &Density) -> Moments {
        let q = &self.q;
        let [(l1, e1, m1), (l2, e2, m2)] = q.terms;
        // the window along each direction: ±WINDOW σ where it has
        // information, the box's range where not
        let window = |k: usize, l: f64, e: Point, m: f64, poly: &Polygon| {
            let (lo, hi) = poly.range(e);
            if k < q.rank {
                let w = WINDOW / l.sqrt();
                ((m - w).max(lo), (m + w).min(hi))
            } else {
                (lo, hi)
            }
        };
        // a direction narrow against the box: the prior is constant across
        // it, which is integrated in closed form
        let narrow_along = |l: f64, e: Point| {
            let (lo, hi) = self.poly.range(e);
            2.0 * WINDOW / l.sqrt() <= NARROW * (hi - lo)
        };
        let narrow = q.rank >= 1 && narrow_along(l1, e1);
        if narrow && q.rank == 2 && narrow_along(l2, e2) && self.inside(WINDOW) {
            return self.gaussian();
        }
        let (a1, b1) = window(0, l1, e1, m1, &self.poly);
        // the box within the first direction's window: its range along the
        // second direction
        let band = self.poly.clip(e1, b1).clip((-e1.0, -e1.1), -a1);
        let (a2, b2) = window(1, l2, e2, m2, &band);
        let mut acc = Accumulator::default();
        if band.n >= 3 && b2 > a2 {
            let (c2, h2) = (0.5 * (a2 + b2), 0.5 * (b2 - a2));
            for (&x2, &w2) in GL_X.iter().zip(&GL_W) {
                let s2 = c2 + h2 * x2;
                // the chord of the band at s2, along e1
                let Some((lo, hi)) = chord(&band, e1, e2, s2) else {
                    continue;
                };
                // the second direction's factor (constant on the chord)
                let outer = if q.rank == 2 {
                    let d = s2 - m2;
                    (-0.5 * l2 * d * d).exp()
                } else {
                    1.0
                };
                if narrow {
                    acc.add_chord(self, prior, (lo, hi), s2, w2 * h2 * outer);
                    continue;
                }
                let (c1, h1) = (0.5 * (lo + hi), 0.5 * (hi - lo));
                for (&x1, &w1) in GL_X.iter().zip(&GL_W) {
                    let s1 = c1 + h1 * x1;
                    let (rho, tau) = (s1 * e1.0 + s2 * e2.0, s1 * e1.1 + s2 * e2.1);
                    if rho.is_nan() || rho <= 0.0 {
                        continue;
                    }
                    let nu = tau / rho;
                    // the mass uniform (density ∝ 1/ρ² in ρ), dτ = ρ dν
                    let density = prior.pdf(nu) / (rho * rho * rho);
                    let d = s1 - m1;
                    let first = if q.rank >= 1 {
                        (-0.5 * l1 * d * d).exp()
                    } else {
                        1.0
                    };
                    let weight = w2 * h2 * w1 * h1 * density * first * outer;
                    if weight > 0.0 && weight.is_finite() {
                        acc.add(weight, (nu, 0.0), (1.0 / rho, 0.0), rho);
                    }
                }
            }
        }
        acc.moments().unwrap_or_else(|| {
            let (rho, tau) = self.fit;
            Moments {
                nu_mean: tau / rho,
                nu_std: 0.0,
                mass_mean: 1.0 / rho,
                mass_std: 0.0,
                rho_mean: rho,
            }
        })
    }

    /// `true` when the ellipse of `k` standard deviations lies inside the box.
    fn inside(&self, k: f64) -> bool {
        let [(l1, e1, m1), (l2, e2, m2)] = self.q.terms;
        let c = (m1 * e1.0 + m2 * e2.0, m1 * e1.1 + m2 * e2.1);
        self.poly.edges().all(|(a, b)| {
            // the outward normal of a counter-clockwise edge
            let n = (b.1 - a.1, a.0 - b.0);
            let (p1, p2) = (n.0 * e1.0 + n.1 * e1.1, n.0 * e2.0 + n.1 * e2.1);
            let reach = k * (p1 * p1 / l1 + p2 * p2 / l2).sqrt();
            n.0 * (c.0 - a.0) + n.1 * (c.1 - a.1) + reach <= 0.0
        })
    }

    /// The moments of the likelihood's Gaussian, well inside the box and
    /// narrow against it (the prior constant across it): its centre and
    /// covariance, the level `τ/ρ` and the mass `1/ρ` to second order.
    fn gaussian(&self) -> Moments {
        let [(l1, e1, m1), (l2, e2, m2)] = self.q.terms;
        let (rho, tau) = (m1 * e1.0 + m2 * e2.0, m1 * e1.1 + m2 * e2.1);
        let (srr, srt, stt) = (
            e1.0 * e1.0 / l1 + e2.0 * e2.0 / l2,
            e1.0 * e1.1 / l1 + e2.0 * e2.1 / l2,
            e1.1 * e1.1 / l1 + e2.1 * e2.1 / l2,
        );
        let (nu, nu_var) = ratio_moments(rho, tau, (srr, srt, stt));
        Moments {
            nu_mean: nu,
            nu_std: nu_var.sqrt(),
            mass_mean: 1.0 / rho + srr / (rho * rho * rho),
            mass_std: srr.sqrt() / (rho * rho),
            rho_mean: rho,
        }
    }
    /// The conditional likelihood of `ν` at `ρ` as a Gaussian's precision
    /// and precision·mean (the level's posterior at that mass, for the
    /// Bayes rule).
    pub fn conditional(&self, rho: f64) -> (f64, f64) {
        // Q(ρ, ρν) = Σ λ (e.0 ρ + e.1 ρ ν − μ)²: in ν, precision Σ λ e.1² ρ²
        let (mut p, mut l) = (0.0, 0.0);
        for &(lam, e, mu) in &self.q.terms[..self.q.rank] {
            let c = e.1 * rho;
            p += lam * c * c;
            l += lam * c * (mu - e.0 * rho);
        }
        (p, l)
    }
}

/// The chord `[lo, hi]` of `poly` along `e1` on the line `e2·θ = s2`.
fn chord(poly: &Polygon, e1: Point, e2: Point, s2: f64) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (a, b) in poly.edges() {
        let (sa, sb) = (e2.0 * a.0 + e2.1 * a.1 - s2, e2.0 * b.0 + e2.1 * b.1 - s2);
        if (sa <= 0.0 && sb >= 0.0) || (sa >= 0.0 && sb <= 0.0) {
            let t = if sa == sb { 0.0 } else { sa / (sa - sb) };
            let p = (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
            let s1 = e1.0 * p.0 + e1.1 * p.1;
            lo = lo.min(s1);
            hi = hi.max(s1);
        }
    }
    (hi > lo).then_some((lo, hi))
}

/// What [`Credible::moments`] gives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Moments {
    /// The level's posterior mean.
    pub nu_mean: f64,
    /// Its standard deviation.
    pub nu_std: f64,
    /// The mass's posterior mean relative to the told mass.
    pub mass_mean: f64,
    /// Its standard deviation (relative).
    pub mass_std: f64,
    /// The posterior mean of `ρ = a/a_told`.
    pub rho_mean: f64,
}

/// `τ/ρ` to second order for `(ρ, τ)` of mean `(rho, tau)` and covariance
/// `(Σ_ρρ, Σ_ρτ, Σ_ττ)`: its mean and variance.
fn ratio_moments(rho: f64, tau: f64, (srr, srt, stt): (f64, f64, f64)) -> (f64, f64) {
    let nu = tau / rho;
    let mean = nu + (nu * srr - srt) / (rho * rho);
    let (g1, g2) = (-nu / rho, 1.0 / rho);
    let var = g1 * g1 * srr + 2.0 * g1 * g2 * srt + g2 * g2 * stt;
    (mean, var.max(0.0))
}

/// Weighted sums for the moments.
#[derive(Default)]
struct Accumulator {
    w: f64,
    nu: f64,
    nu2: f64,
    mass: f64,
    mass2: f64,
    rho: f64,
}

impl Accumulator {
    /// A node of weight `w` with the level's and the mass's (mean,
    /// variance) there, and `ρ`.
    fn add(&mut self, w: f64, nu: (f64, f64), mass: (f64, f64), rho: f64) {
        self.w += w;
        self.nu += w * nu.0;
        self.nu2 += w * (nu.0 * nu.0 + nu.1);
        self.mass += w * mass.0;
        self.mass2 += w * (mass.0 * mass.0 + mass.1);
        self.rho += w * rho;
    }

    /// The chord `[lo, hi]` of the first (narrow) direction at `s2`, of
    /// weight `w` before the first direction's factor: that factor is a
    /// normal truncated to the chord, the prior taken at its mean.
    fn add_chord(
        &mut self,
        set: &Credible,
        prior: &Density,
        (lo, hi): (f64, f64),
        s2: f64,
        w: f64,
    ) {
        let [(l1, e1, m1), (_, e2, _)] = set.q.terms;
        let sd = 1.0 / l1.sqrt();
        let (alpha, beta) = ((lo - m1) / sd, (hi - m1) / sd);
        let z = if alpha > 0.0 {
            std_normal_sf(alpha) - std_normal_sf(beta)
        } else {
            std_normal_cdf(beta) - std_normal_cdf(alpha)
        };
        if z.is_nan() || z <= 0.0 {
            return;
        }
        let (pa, pb) = (std_normal_pdf(alpha), std_normal_pdf(beta));
        let shift = (pa - pb) / z;
        let mean = m1 + sd * shift;
        let var = (sd * sd * (1.0 + (alpha * pa - beta * pb) / z - shift * shift)).max(0.0);
        // (ρ, τ) along the chord: linear in s1
        let (rho, tau) = (mean * e1.0 + s2 * e2.0, mean * e1.1 + s2 * e2.1);
        if rho.is_nan() || rho <= 0.0 {
            return;
        }
        let cov = (var * e1.0 * e1.0, var * e1.0 * e1.1, var * e1.1 * e1.1);
        let nu = ratio_moments(rho, tau, cov);
        let mass = (
            1.0 / rho + cov.0 / (rho * rho * rho),
            cov.0 / (rho * rho * rho * rho),
        );
        let density = prior.pdf(nu.0) / (rho * rho * rho);
        let weight = w * z * sd * density;
        if weight > 0.0 && weight.is_finite() {
            self.add(weight, nu, mass, rho);
        }
    }

    fn moments(&self) -> Option<Moments> {
        if self.w.is_nan() || self.w <= 0.0 {
            return None;
        }
        let (nu, mass) = (self.nu / self.w, self.mass / self.w);
        let var = |s2: f64, m: f64| (s2 / self.w - m * m).max(0.0).sqrt();
        Some(Moments {
            nu_mean: nu,
            nu_std: var(self.nu2, nu),
            mass_mean: mass,
            mass_std: var(self.mass2, mass),
            rho_mean: self.rho / self.w,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::density::{DensityKind, Support};

    fn the_box() -> PairBox {
        PairBox {
            rho: (1.0 / 1.1, 1.0 / 0.9),
            nu: (0.2, 0.4),
        }
    }

    /// The information of exact readings `y = v0 + ρ·A − τ·B` at the pair
    /// `(ρ, τ)`, for the columns `A`, `B` of a segment (σ = 1): `M` and `l`.
    fn information(a: &[f64], b: &[f64], truth: Point) -> (f64, f64, f64, Point) {
        let n = a.len() as f64;
        let y: Vec<f64> = a
            .iter()
            .zip(b)
            .map(|(a, b)| 0.3 + truth.0 * a - truth.1 * b)
            .collect();
        let mean = |v: &[f64]| v.iter().sum::<f64>() / n;
        let (ma, mb, my) = (mean(a), mean(b), mean(&y));
        let cov = |u: &[f64], mu: f64, v: &[f64], mv: f64| {
            u.iter()
                .zip(v)
                .map(|(u, v)| (u - mu) * (v - mv))
                .sum::<f64>()
        };
        (
            cov(a, ma, a, ma),
            -cov(a, ma, b, mb),
            cov(b, mb, b, mb),
            (cov(&y, my, a, ma), -cov(&y, my, b, mb)),
        )
    }

    /// The extremes of `C` against a dense scan of the box.
    fn scan(q: &Quadratic, b: &PairBox, z: f64) -> (Point, Point) {
        let c = Credible::new(*q, b, z);
        let n = 2000;
        let (mut lo, mut hi) = ((f64::INFINITY, 0.0), (f64::NEG_INFINITY, 0.0));
        for i in 0..=n {
            let rho = b.rho.0 + (b.rho.1 - b.rho.0) * i as f64 / n as f64;
            for j in 0..=n {
                let nu = b.nu.0 + (b.nu.1 - b.nu.0) * j as f64 / n as f64;
                let p = (rho, rho * nu);
                if q.at(p) <= c.level + 1e-9 {
                    if lex_less(p, lo) {
                        lo = p;
                    }
                    if lex_less(hi, p) {
                        hi = p;
                    }
                }
            }
        }
        (lo, hi)
    }

    #[test]
    fn one_command_leaves_a_ridge_and_the_law_takes_its_heaviest_end() {
        // u = +1 throughout: A = B (Coulomb, one direction): only ρ − τ
        let a: Vec<f64> = (0..200).map(|j| 1e-3 * j as f64).collect();
        let truth = (1.0, 0.3);
        let (mrr, mrt, mtt, l) = information(&a, &a, truth);
        let b = the_box();
        let q = Quadratic::new(mrr * 1e8, mrt * 1e8, mtt * 1e8, (l.0 * 1e8, l.1 * 1e8), &b);
        assert_eq!(q.rank(), 1);
        let c = Credible::new(q, &b, 3.09);
        let lowest = c.extreme(1.0);
        // the ridge ρ − τ = 0.7 meets the box first at ρ = 1/1.1 (ν = 0.23)
        assert!((lowest.0 - 1.0 / 1.1).abs() < 1e-12, "{lowest:?}");
        assert!((lowest.0 - lowest.1 - 0.7).abs() < 1e-3, "{lowest:?}");
        let highest = c.extreme(-1.0);
        // ... and leaves it at ν = 0.4: ρ = 0.7/0.6
        assert!((highest.0 - 1.0 / 0.9).abs() < 1e-12, "{highest:?}");
        assert!((highest.0 - highest.1 - 0.7).abs() < 1e-3, "{highest:?}");
        let (slo, shi) = scan(&q, &b, 3.09);
        assert!((slo.0 - lowest.0).abs() < 2e-4 && (shi.0 - highest.0).abs() < 2e-4);
    }

    #[test]
    fn a_second_command_identifies_the_pair() {
        // 200 steps at u = +1, then one at u = −0.3 (the switching step's
        // fraction): exact readings give the pair itself
        let (mut a, mut b) = (vec![0.0], vec![0.0]);
        for j in 1..=201 {
            let u = if j <= 200 { 1.0 } else { -0.3 };
            a.push(a[j - 1] + 1e-3 * u);
            b.push(b[j - 1] + 1e-3);
        }
        let truth = (1.05, 1.05 * 0.27);
        let (mrr, mrt, mtt, l) = information(&a, &b, truth);
        let bx = the_box();
        let s = 1e14; // σ = 1e-7
        let q = Quadratic::new(mrr * s, mrt * s, mtt * s, (l.0 * s, l.1 * s), &bx);
        assert_eq!(q.rank(), 2);
        let c = Credible::new(q, &bx, 3.09);
        for sign in [1.0, -1.0] {
            let p = c.extreme(sign);
            assert!(
                (p.0 - truth.0).abs() < 1e-3 && (p.1 - truth.1).abs() < 1e-3,
                "{p:?}"
            );
        }
        assert!((c.fit.0 - truth.0).abs() < 1e-9 && (c.fit.1 - truth.1).abs() < 1e-9);
    }

    #[test]
    fn the_extremes_are_those_of_a_scan() {
        let b = the_box();
        // ellipses inside, across and outside the box
        for (m, rho0, nu0) in [
            ([4e3, -3e3, 5e3], 1.0, 0.3),
            ([4e3, 3.9e3, 4e3], 0.95, 0.25),
            ([1e4, 0.0, 1e2], 1.2, 0.35),
            ([2e2, 1e2, 3e2], 1.0, 0.1),
        ] {
            let c = (rho0, rho0 * nu0);
            let l = (m[0] * c.0 + m[1] * c.1, m[1] * c.0 + m[2] * c.1);
            let q = Quadratic::new(m[0], m[1], m[2], l, &b);
            let cr = Credible::new(q, &b, 2.0);
            let (lo, hi) = scan(&q, &b, 2.0);
            let (plo, phi) = (cr.extreme(1.0), cr.extreme(-1.0));
            // in the set, and no scanned point beyond it (the scan's grid
            // is 1e-4 in ρ)
            for p in [plo, phi] {
                assert!(
                    cr.poly.contains(p) && q.at(p) <= cr.level * (1.0 + 1e-9) + 1e-9,
                    "{m:?}: {p:?}"
                );
            }
            assert!(
                lo.0 >= plo.0 - 1e-12 && lo.0 <= plo.0 + 1.1e-4,
                "{m:?}: {plo:?} vs {lo:?}"
            );
            assert!(
                hi.0 <= phi.0 + 1e-12 && hi.0 >= phi.0 - 1.1e-4,
                "{m:?}: {phi:?} vs {hi:?}"
            );
        }
    }

    /// The moments by a midpoint rule over the box in `(ρ, ν)`, the cells
    /// refined to the likelihood's width: `n × n` cells on the range of
    /// `ρ` and of `ν` where the likelihood is above `e^{−32}` (a scan).
    fn reference(q: &Quadratic, b: &PairBox, prior: &Density, q_min: f64) -> Moments {
        let n = 800;
        let like = |rho: f64, nu: f64| (-(q.at((rho, rho * nu)) - q_min) * 0.5).exp();
        // the window: a coarse scan, one coarse cell of margin
        let m = 400;
        let (mut r0, mut r1, mut n0, mut n1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        let (dr, dn) = ((b.rho.1 - b.rho.0) / m as f64, (b.nu.1 - b.nu.0) / m as f64);
        for i in 0..=m {
            for j in 0..=m {
                let (rho, nu) = (b.rho.0 + dr * i as f64, b.nu.0 + dn * j as f64);
                if like(rho, nu) > (-32.0f64).exp() {
                    (r0, r1, n0, n1) = (r0.min(rho), r1.max(rho), n0.min(nu), n1.max(nu));
                }
            }
        }
        let (r0, r1) = ((r0 - dr).max(b.rho.0), (r1 + dr).min(b.rho.1));
        let (n0, n1) = ((n0 - dn).max(b.nu.0), (n1 + dn).min(b.nu.1));
        let mut acc = Accumulator::default();
        for i in 0..n {
            let rho = r0 + (r1 - r0) * (i as f64 + 0.5) / n as f64;
            for j in 0..n {
                let nu = n0 + (n1 - n0) * (j as f64 + 0.5) / n as f64;
                // uniform mass: density ∝ 1/ρ² in ρ
                let w = prior.pdf(nu) / (rho * rho) * like(rho, nu);
                acc.add(w, (nu, 0.0), (1.0 / rho, 0.0), rho);
            }
        }
        acc.moments().unwrap()
    }

    #[test]
    fn the_moments_are_those_of_a_quadrature() {
        let b = the_box();
        // the ridge of one command (u = +1: A = B), σ = 1e-3
        let a: Vec<f64> = (0..100).map(|j| 1e-3 * j as f64).collect();
        let (rr, rt, tt, lr) = information(&a, &a, (1.0, 0.3));
        let ridge = [rr * 1e6, rt * 1e6, tt * 1e6];
        let ridge_l = (lr.0 * 1e6, lr.1 * 1e6);
        for kind in [DensityKind::Uniform, DensityKind::Beta { a: 2.0, b: 3.0 }] {
            let prior = Density::new(Support::new(0.2, 0.4).unwrap(), kind).unwrap();
            let cases: Vec<([f64; 3], Point)> = vec![
                // wide: the product rule
                ([4e3, -3e3, 5e3], (1.0, 0.3)),
                ([3e2, 0.0, 1e2], (1.05, 0.3)),
                // narrow along one direction, cut by the box
                ([1e6, 9.99e5, 1e6], (1.0, 0.3)),
                ([1e7, 0.0, 1e2], (1.1, 0.35)),
                // narrow and inside: the Gaussian
                ([1e8, 5e7, 1e8], (1.0, 0.3)),
            ];
            let mut quadratics: Vec<Quadratic> = cases
                .iter()
                .map(|&(m, (rho0, nu0))| {
                    let c = (rho0, rho0 * nu0);
                    let l = (m[0] * c.0 + m[1] * c.1, m[1] * c.0 + m[2] * c.1);
                    Quadratic::new(m[0], m[1], m[2], l, &b)
                })
                .collect();
            quadratics.push(Quadratic::new(ridge[0], ridge[1], ridge[2], ridge_l, &b));
            for q in quadratics {
                let cr = Credible::new(q, &b, 3.0);
                let got = cr.moments(&prior);
                let want = reference(&q, &b, &prior, cr.q_min);
                let close = |g: f64, w: f64, s: f64| (g - w).abs() <= 0.01 * s + 1e-12;
                assert!(
                    close(got.nu_mean, want.nu_mean, want.nu_std)
                        && close(got.mass_mean, want.mass_mean, want.mass_std)
                        && close(got.nu_std, want.nu_std, want.nu_std)
                        && close(got.mass_std, want.mass_std, want.mass_std),
                    "{q:?}: {got:?} vs {want:?}"
                );
            }
        }
    }
}
