//! Friction-level processes `V(ω, t)` (docs/design.md section 1, paper [18]-[19]):
//! continuous, bounded realisations in `[ν−, ν+]`, reproducible from a seed.
//!
//! # Generator and sub-streams
//! All randomness comes from **ChaCha12** (`rand_chacha::ChaCha12Rng`, the
//! stream cipher of D. J. Bernstein with 12 rounds), keyed by the `seed`:
//! key = the 8 little-endian bytes of `seed` followed by 24 zero bytes. Each
//! use has its own ChaCha stream id (the 64-bit nonce), so the sub-streams
//! never overlap and adding one never shifts another:
//!
//! | stream | use |
//! | --- | --- |
//! | 1 | `constant`: the level's uniform rank |
//! | 2 | `ou`: the innovations `Z_k`, one per grid index `k` |
//! | 3 | `position`: the random Fourier features |
//! | 4 | the sensors' noise: draws `2k` (position) and `2k + 1` (velocity) at communication point `k` ([`super::sensor`]) |
//!
//! Draw `k` of a stream is the `u64` `w_k = lo + 2³²·hi` made of the 32-bit
//! words `2k` (`lo`) and `2k + 1` (`hi`) of that stream; its uniform is
//! `u_k = (⌊w_k / 2¹¹⌋ + ½)·2⁻⁵³ ∈ (0, 1)` and its normal `Z_k = Φ⁻¹(u_k)`.
//! ChaCha is a fixed, published function, so the words (and `u_k`) are
//! bit-identical on every machine and every version of this crate; the
//! normals and levels go through `f64` transcendental functions (`erfc⁻¹`,
//! `exp`, `cos`), identical on one platform and within a few ulps across
//! platforms. Since draw `k` is addressed by its index (`set_word_pos`), a
//! value never depends on which other values were asked for before: the
//! realisation is a pure function of `(seed, t)` (of `(seed, x1)` for
//! `position`), whatever the step sequence, the order of the queries, or a
//! rollback of the plant.
//!
//! # The processes
//! * `constant`: `V ≡ H⁻¹(u_0)` (stream 1); exactly `ν−` when `ν− = ν+`.
//! * `ou`: `V(t) = G(Y(t))` with `G = H⁻¹∘Φ` ([`super::rank_map`]) and `Y` a
//!   standard Ornstein–Uhlenbeck process (`E[Y(s)Y(s+r)] = exp(−|r|/τ)`),
//!   sampled exactly on the grid `t_k = t_start + k·δ`, `δ = τ/32`:
//!   `Y_0 = Z_0`, `Y_{k+1} = ρ·Y_k + √(1 − ρ²)·Z_{k+1}`, `ρ = exp(−δ/τ)`.
//!   Between grid points **`Y` is interpolated linearly and renormalised to
//!   unit variance**, `Y(t) = ((1−θ)Y_k + θY_{k+1}) / s(θ)`,
//!   `s(θ)² = 1 − 2θ(1−θ)(1−ρ)`, `θ = (t − t_k)/δ`, and only then mapped by
//!   `G`. For every fixed `t`, `Y(t)` is an exact linear combination of two
//!   jointly normal grid values with unit variance, hence exactly `N(0, 1)`,
//!   so **the marginal of `V(t)` is exactly `h` at every `t`**, not only on
//!   the grid (plain linear interpolation of `Y` or of `V` would shrink it
//!   towards the middle between grid points). The path is continuous and
//!   smooth inside each cell; the autocorrelation of `Y` is exactly
//!   `exp(−lag/τ)` at grid lags and within about `1/(4·32)` of it in between.
//!   The grid is fixed by `τ` and `t_start` alone, never by the steps.
//! * `position`: `V(x1) = G(W(x1))`, `W` a random-Fourier-feature field of
//!   `M = 32` features, `W(x) = Σ_j a_j cos(ω_j x) + b_j sin(ω_j x)`,
//!   `ω_j ~ N(0, 1/ℓ²)`, `a_j, b_j ~ N(0, 1/M)` (stream 3, draws
//!   `3j, 3j+1, 3j+2`). Given the frequencies `W` is a smooth Gaussian field
//!   with unit variance at every `x`, so again the marginal of `V(x)` is
//!   exactly `h`; its covariance averaged over the frequencies is
//!   `exp(−d²/(2ℓ²))` (each realisation has the empirical spectrum of its 32
//!   frequencies). `x1` is the absolute position along the guideway.

use rand_chacha::ChaCha12Rng;
use rand_core::{Rng, SeedableRng};
use serde::{Deserialize, Serialize};

use super::rank_map::{RankMap, Shared};
use crate::bound;
use crate::density::{Density, std_normal_quantile};
use crate::error::{Key, ParamResult, finite, positive};

/// The shortest correlation time of the `ou` process (s): 10 µs, far
/// below any mechanical friction variation, and at most about 3000 grid
/// cells per millisecond of simulated time.
pub const TAU_MIN: f64 = 1e-5;
/// The shortest correlation length of the `position` process (m): 10 µm.
pub const ELL_MIN: f64 = 1e-5;
/// Grid cells per correlation time of the `ou` process (`δ = τ / 32`).
pub const OU_CELLS_PER_TAU: f64 = 32.0;
/// Grid values generated together (one ChaCha seek per block).
const BLOCK: usize = 64;
/// Blocks between two stored checkpoints of the `ou` score.
const STRIDE: usize = 16;
/// Random Fourier features of the `position` field.
pub const POSITION_FEATURES: usize = 32;

const STREAM_CONSTANT: u64 = 1;
const STREAM_OU: u64 = 2;
const STREAM_POSITION: u64 = 3;
/// The sensors' noise (see the module docs), used by [`super::sensor`].
pub(super) const STREAM_SENSOR: u64 = 4;

/// Which friction-level process (the FMU enumeration `process`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum ProcessKind {
    /// One draw from the density at initialisation.
    Constant,
    /// `H⁻¹(Φ(Y(t)))`, `Y` Ornstein–Uhlenbeck with correlation time `tau` (s).
    Ou {
        /// `tau` (s), `> 0`.
        tau: f64,
    },
    /// `H⁻¹(Φ(W(x1)))`, `W` a smooth Gaussian field of position with
    /// correlation length `ell` (m).
    Position {
        /// `ell` (m), `> 0`.
        ell: f64,
    },
}

/// A realisation of the friction level: a deterministic function of time
/// (and position) given the seed; cheap to clone (the tables are shared).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrictionProcess {
    seed: u64,
    law: Law,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
enum Law {
    Constant { map: RankMap, y: f64, nu: f64 },
    Ou(Ou),
    Position(Field),
}

/// The ChaCha12 generator of `seed` on `stream`, at draw `k`.
pub(super) fn generator(seed: u64, stream: u64, k: u64) -> ChaCha12Rng {
    let mut key = [0u8; 32];
    key[..8].copy_from_slice(&seed.to_le_bytes());
    let mut rng = ChaCha12Rng::from_seed(key);
    rng.set_stream(stream);
    rng.set_word_pos(2 * u128::from(k));
    rng
}

/// The next draw as a uniform in `(0, 1)` (see the module docs).
fn next_uniform(rng: &mut ChaCha12Rng) -> f64 {
    let lo = u64::from(rng.next_u32());
    let hi = u64::from(rng.next_u32());
    let w = lo | (hi << 32);
    ((w >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
}

pub(super) fn next_normal(rng: &mut ChaCha12Rng) -> f64 {
    std_normal_quantile(next_uniform(rng))
}

impl FrictionProcess {
    /// A validated process of `kind` with marginal `density`, seeded by
    /// `seed`, starting at time `t_start` (the `ou` grid is anchored there).
    pub fn new(kind: ProcessKind, density: &Density, seed: u64, t_start: f64) -> ParamResult<Self> {
        finite("start_time", t_start)?;
        let law = match kind {
            ProcessKind::Constant => {
                let map = RankMap::exact(density);
                let (y, nu) = constant_draw(&map, seed);
                Law::Constant { map, y, nu }
            }
            ProcessKind::Ou { tau } => {
                positive("tau", tau)?;
                if tau < TAU_MIN {
                    // The ou grid has 32 cells per tau and a step draws every
                    // cell it crosses: a tau far below the steps an importer
                    // uses would make one step take minutes.
                    return Err(crate::error::ParamError::real(
                        "tau",
                        tau,
                        bound![format!("{TAU_MIN:e} <= "), Key("tau"), " < inf (s)"],
                    ));
                }
                Law::Ou(Ou::new(RankMap::tabulated(density), tau, t_start, seed))
            }
            ProcessKind::Position { ell } => {
                positive("ell", ell)?;
                if ell < ELL_MIN {
                    // The integrator resolves the field along the path: a
                    // correlation length far below the distance of one step
                    // would make one step take seconds.
                    return Err(crate::error::ParamError::real(
                        "ell",
                        ell,
                        bound![format!("{ELL_MIN:e} <= "), Key("ell"), " < inf (m)"],
                    ));
                }
                Law::Position(Field::new(RankMap::tabulated(density), ell, seed))
            }
        };
        Ok(Self { seed, law })
    }

    /// The same process (kind, density, tables, start time) with another
    /// seed: a new independent realisation without rebuilding the tables
    /// (Monte Carlo over realisations).
    pub fn reseeded(&self, seed: u64) -> Self {
        let law = match &self.law {
            Law::Constant { map, .. } => {
                let (y, nu) = constant_draw(map, seed);
                Law::Constant {
                    map: map.clone(),
                    y,
                    nu,
                }
            }
            Law::Ou(ou) => Law::Ou(Ou::new(ou.map.clone(), ou.tau, ou.t_start, seed)),
            Law::Position(f) => Law::Position(Field::new(f.map.clone(), f.ell, seed)),
        };
        Self { seed, law }
    }

    /// The seed.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The kind and its parameter.
    pub fn kind(&self) -> ProcessKind {
        match &self.law {
            Law::Constant { .. } => ProcessKind::Constant,
            Law::Ou(ou) => ProcessKind::Ou { tau: ou.tau },
            Law::Position(f) => ProcessKind::Position { ell: f.ell },
        }
    }

    /// The density `h` of the marginal.
    pub fn density(&self) -> &Density {
        match &self.law {
            Law::Constant { map, .. } => map.density(),
            Law::Ou(ou) => ou.map.density(),
            Law::Position(f) => f.map.density(),
        }
    }

    /// The level `V` at time `t` and position `x1`. `&mut` because the `ou`
    /// process keeps a cache of grid values; the value does not depend on it.
    #[inline]
    pub fn level(&mut self, t: f64, x1: f64) -> f64 {
        match &mut self.law {
            Law::Constant { nu, .. } => *nu,
            Law::Ou(ou) => {
                let y = ou.gaussian(t);
                ou.map.eval(y)
            }
            Law::Position(f) => f.map.eval(f.gaussian(x1)),
        }
    }

    /// The underlying standard normal (`Y(t)`, `W(x1)`, or `Φ⁻¹(u_0)` for
    /// `constant`): `V = H⁻¹(Φ(·))` of it.
    pub fn gaussian(&mut self, t: f64, x1: f64) -> f64 {
        match &mut self.law {
            Law::Constant { y, .. } => *y,
            Law::Ou(ou) => ou.gaussian(t),
            Law::Position(f) => f.gaussian(x1),
        }
    }

    /// `true` when `V` changes with time at a fixed position (`ou`).
    pub fn varies_in_time(&self) -> bool {
        matches!(self.law, Law::Ou(_))
    }

    /// `true` when `V` changes with position (`position`).
    pub fn varies_in_position(&self) -> bool {
        matches!(self.law, Law::Position(_))
    }

    /// The first grid time strictly after `t` (`inf` without a time grid).
    /// Between two grid times `V(t)` is smooth.
    pub fn next_grid_time(&self, t: f64) -> f64 {
        match &self.law {
            Law::Ou(ou) => ou.next_grid_time(t),
            _ => f64::INFINITY,
        }
    }

    /// Inside the grid cell `(t, next_grid_time(t))`, the time where `Y`
    /// (hence `V`) turns, if it does: `V` is monotone on both sides.
    pub fn turning_time(&mut self, t: f64) -> Option<f64> {
        match &mut self.law {
            Law::Ou(ou) => ou.turning_time(t),
            _ => None,
        }
    }
}

/// The constant level and its normal score from stream 1.
fn constant_draw(map: &RankMap, seed: u64) -> (f64, f64) {
    let u = next_uniform(&mut generator(seed, STREAM_CONSTANT, 0));
    (std_normal_quantile(u), map.density().quantile(u))
}

/// The Ornstein–Uhlenbeck score `Y` on its grid, with block checkpoints.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Ou {
    map: RankMap,
    seed: u64,
    tau: f64,
    t_start: f64,
    /// Grid spacing `δ = τ / 32`.
    delta: f64,
    /// `ρ = exp(−δ/τ)`, the one-cell correlation.
    rho: f64,
    /// `√(1 − ρ²)`, the innovation scale.
    innovation: f64,
    /// `Y` at `k = m·STRIDE·BLOCK`, for `m < checkpoints.len()` (filled
    /// forwards; 8 bytes per 1024 grid cells, so a long run stays cheap to
    /// clone and to serialise).
    checkpoints: Vec<f64>,
    /// The block `j` whose values `Y_{jB} ..= Y_{(j+1)B}` are in `values`.
    block: usize,
    values: Vec<f64>,
}

impl Ou {
    fn new(map: RankMap, tau: f64, t_start: f64, seed: u64) -> Self {
        let delta = tau / OU_CELLS_PER_TAU;
        let rho = (-1.0 / OU_CELLS_PER_TAU).exp();
        let y0 = next_normal(&mut generator(seed, STREAM_OU, 0));
        let mut ou = Self {
            map,
            seed,
            tau,
            t_start,
            delta,
            rho,
            innovation: (1.0 - rho * rho).sqrt(),
            checkpoints: vec![y0],
            block: 0,
            values: Vec::with_capacity(BLOCK + 1),
        };
        ou.fill_block(0, y0);
        ou
    }

    /// Computes `Y_{jB} ..= Y_{(j+1)B}` from `Y_{jB} = y` and records the
    /// checkpoint at its end when it is due.
    fn fill_block(&mut self, j: usize, mut y: f64) {
        let first = (j * BLOCK) as u64;
        let mut rng = generator(self.seed, STREAM_OU, first + 1);
        self.values.clear();
        self.values.push(y);
        for _ in 0..BLOCK {
            y = self.rho * y + self.innovation * next_normal(&mut rng);
            self.values.push(y);
        }
        if (j + 1).is_multiple_of(STRIDE) && self.checkpoints.len() == (j + 1) / STRIDE {
            self.checkpoints.push(y);
        }
        self.block = j;
    }

    /// Makes block `j` the cached one: from the cached block when `j` is
    /// ahead of it, else from the last checkpoint at or before `j`.
    fn load_block(&mut self, j: usize) {
        if self.block == j && !self.values.is_empty() {
            return;
        }
        let m = (j / STRIDE).min(self.checkpoints.len() - 1);
        let (mut jj, mut y) = (m * STRIDE, self.checkpoints[m]);
        if self.block < j && self.block + 1 > jj && !self.values.is_empty() {
            (jj, y) = (self.block + 1, self.values[BLOCK]);
        }
        loop {
            self.fill_block(jj, y);
            if jj == j {
                return;
            }
            y = self.values[BLOCK];
            jj += 1;
        }
    }

    /// `Y_k`.
    fn grid_value(&mut self, k: usize) -> f64 {
        self.load_block(k / BLOCK);
        self.values[k % BLOCK]
    }

    /// The cell `k` and position `θ ∈ [0, 1)` of `t`.
    #[inline]
    fn cell(&self, t: f64) -> (usize, f64) {
        let s = ((t - self.t_start) / self.delta).max(0.0);
        let k = s as usize;
        (k, s - k as f64)
    }

    /// `Y(t)`: interpolated and renormalised (module docs).
    #[inline]
    fn gaussian(&mut self, t: f64) -> f64 {
        let (k, th) = self.cell(t);
        let (j, i) = (k / BLOCK, k % BLOCK);
        if j != self.block || self.values.is_empty() {
            self.load_block(j);
        }
        let (a, b) = (self.values[i], self.values[i + 1]);
        let s2 = 1.0 - 2.0 * th * (1.0 - th) * (1.0 - self.rho);
        (a + th * (b - a)) / s2.sqrt()
    }

    fn grid_time(&self, k: usize) -> f64 {
        self.t_start + k as f64 * self.delta
    }

    fn next_grid_time(&self, t: f64) -> f64 {
        let (k, _) = self.cell(t);
        let next = self.grid_time(k + 1);
        if next > t {
            next
        } else {
            self.grid_time(k + 2)
        }
    }

    /// The extremum of `Y` in the cell that starts at or contains `t`:
    /// `dY/dθ = 0` at `θ* = (b − ρa) / ((1 − ρ)(a + b))` (a single root, so
    /// `Y` is monotone on each side of it).
    fn turning_time(&mut self, t: f64) -> Option<f64> {
        let end = self.next_grid_time(t);
        let k = (((end - self.t_start) / self.delta).round() as usize).saturating_sub(1);
        let (a, b) = (self.grid_value(k), self.grid_value(k + 1));
        let den = (1.0 - self.rho) * (a + b);
        if den == 0.0 {
            return None;
        }
        let th = (b - self.rho * a) / den;
        let tt = self.grid_time(k) + th * self.delta;
        (th > 0.0 && th < 1.0 && tt > t && tt < end).then_some(tt)
    }
}

/// The random-Fourier-feature field `W(x)` (module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Field {
    map: RankMap,
    ell: f64,
    /// `(ω_j, a_j, b_j)`.
    features: Shared<Vec<[f64; 3]>>,
}

impl Field {
    fn new(map: RankMap, ell: f64, seed: u64) -> Self {
        let mut rng = generator(seed, STREAM_POSITION, 0);
        let amp = 1.0 / (POSITION_FEATURES as f64).sqrt();
        let features = (0..POSITION_FEATURES)
            .map(|_| {
                let w = next_normal(&mut rng) / ell;
                let a = amp * next_normal(&mut rng);
                let b = amp * next_normal(&mut rng);
                [w, a, b]
            })
            .collect();
        Self {
            map,
            ell,
            features: Shared(std::sync::Arc::new(features)),
        }
    }

    #[inline]
    fn gaussian(&self, x: f64) -> f64 {
        self.features
            .iter()
            .map(|&[w, a, b]| {
                let (s, c) = (w * x).sin_cos();
                a * c + b * s
            })
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::density::{DensityKind, Support};

    fn uniform() -> Density {
        Density::new(Support::new(0.1, 0.5).unwrap(), DensityKind::Uniform).unwrap()
    }

    #[test]
    fn parameters_are_validated_with_names() {
        let d = uniform();
        let e = FrictionProcess::new(ProcessKind::Ou { tau: 0.0 }, &d, 1, 0.0).unwrap_err();
        assert_eq!(e.name, "tau");
        let e = FrictionProcess::new(ProcessKind::Ou { tau: f64::NAN }, &d, 1, 0.0).unwrap_err();
        assert_eq!(e.name, "tau");
        let e = FrictionProcess::new(ProcessKind::Position { ell: -1.0 }, &d, 1, 0.0).unwrap_err();
        assert_eq!(e.name, "ell");
        let e = FrictionProcess::new(ProcessKind::Constant, &d, 1, f64::INFINITY).unwrap_err();
        assert_eq!(e.name, "start_time");
    }

    #[test]
    fn the_stream_is_pinned() {
        // Regression values: the realisation of a seed must never change.
        let u = next_uniform(&mut generator(42, STREAM_CONSTANT, 0));
        let mut rng = generator(42, STREAM_CONSTANT, 0);
        let w = u64::from(rng.next_u32()) | (u64::from(rng.next_u32()) << 32);
        assert_eq!(u, ((w >> 11) as f64 + 0.5) / 9007199254740992.0);
        assert_eq!(w, PINNED_W);
        // seeking to draw 5 equals drawing 5 times
        let mut a = generator(7, STREAM_OU, 0);
        for _ in 0..5 {
            next_uniform(&mut a);
        }
        assert_eq!(
            next_uniform(&mut a),
            next_uniform(&mut generator(7, STREAM_OU, 5))
        );
    }

    /// The first `u64` of ChaCha12 keyed by seed 42 on stream 1.
    const PINNED_W: u64 = 6_050_850_218_938_014_138;

    #[test]
    fn constant_point_support_is_deterministic() {
        let d = Density::new(Support::new(0.3, 0.3).unwrap(), DensityKind::Uniform).unwrap();
        for seed in 0..10 {
            let mut p = FrictionProcess::new(ProcessKind::Constant, &d, seed, 0.0).unwrap();
            assert_eq!(p.level(1.0, 2.0), 0.3);
        }
    }

    #[test]
    fn ou_is_independent_of_query_order_and_grid_values_are_ar1() {
        let d = uniform();
        let p = FrictionProcess::new(ProcessKind::Ou { tau: 0.2 }, &d, 9, 0.5).unwrap();
        // 400 times over 55 s (8800 cells, 8 checkpoints), forwards,
        // backwards and in a scrambled order
        let times: Vec<f64> = (0..400).map(|i| 0.5 + 0.137 * i as f64).collect();
        let mut fwd = p.clone();
        let a: Vec<f64> = times.iter().map(|&t| fwd.level(t, 0.0)).collect();
        let mut bwd = p.clone();
        let mut b: Vec<f64> = times.iter().rev().map(|&t| bwd.level(t, 0.0)).collect();
        b.reverse();
        assert_eq!(a, b);
        let mut mixed = p.clone();
        for i in 0..400 {
            let j = (i * 157) % 400;
            assert_eq!(mixed.level(times[j], 0.0), a[j]);
        }
        // a fresh process asked only for the last time agrees too
        let mut fresh = p.clone();
        assert_eq!(fresh.level(times[399], 0.0), a[399]);
        // grid values follow the recursion to the bit
        let Law::Ou(mut ou) = p.law.clone() else {
            unreachable!()
        };
        let mut rng = generator(9, STREAM_OU, 0);
        let mut y = next_normal(&mut rng);
        for k in 0..5000 {
            assert_eq!(ou.grid_value(k), y, "k = {k}");
            y = ou.rho * y + ou.innovation * next_normal(&mut rng);
        }
    }

    #[test]
    fn ou_turning_time_splits_cells_into_monotone_pieces() {
        let d = uniform();
        let mut p = FrictionProcess::new(ProcessKind::Ou { tau: 0.1 }, &d, 3, 0.0).unwrap();
        let mut t = 0.0;
        for _ in 0..200 {
            let end = p.next_grid_time(t);
            assert!(end > t);
            let mut cuts = vec![t];
            cuts.extend(p.turning_time(t));
            cuts.push(end);
            for w in cuts.windows(2) {
                let n = 50;
                let ys: Vec<f64> = (0..=n)
                    .map(|i| p.gaussian(w[0] + (w[1] - w[0]) * i as f64 / n as f64, 0.0))
                    .collect();
                let up = ys.windows(2).all(|v| v[1] >= v[0] - 1e-15);
                let down = ys.windows(2).all(|v| v[1] <= v[0] + 1e-15);
                assert!(up || down, "not monotone on {w:?}");
            }
            t = end;
        }
    }

    #[test]
    fn reseeding_shares_tables_and_changes_the_path() {
        let d = uniform();
        let mut p = FrictionProcess::new(ProcessKind::Ou { tau: 0.1 }, &d, 3, 0.0).unwrap();
        let mut q = p.reseeded(4);
        assert_eq!(q.seed(), 4);
        assert_ne!(p.level(0.3, 0.0), q.level(0.3, 0.0));
        let mut r = q.reseeded(3);
        assert_eq!(p.level(0.77, 0.0), r.level(0.77, 0.0));
    }
}
