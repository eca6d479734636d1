//! What the readings say of the level: the running sums of the motion
//! segment, the closed segments' precision and precision·mean, the last
//! reading, the filter's state for time-varying levels.

use serde::{Deserialize, Serialize};

use super::filter::Filter;

/// The running sums of one motion segment (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub(super) struct Segment {
    pub(super) w: f64,
    pub(super) sr: f64,
    pub(super) sb: f64,
    pub(super) sbb: f64,
    pub(super) srb: f64,
    /// `A_j`, `B_j` of the last reading.
    pub(super) a: f64,
    pub(super) b: f64,
    /// The pair's sums `ΣA`, `ΣA²`, `ΣAB`, `Σ r·A` (a mass known to a
    /// range only; zero otherwise).
    pub(super) pair: [f64; 4],
}

impl Segment {
    pub(super) fn add(&mut self, r: f64, b: f64) {
        self.w += 1.0;
        self.sr += r;
        self.sb += b;
        self.sbb += b * b;
        self.srb += r * b;
    }

    /// The pair's sums of the reading just added (`r`, `A`, `B`).
    pub(super) fn add_pair(&mut self, r: f64, a: f64, b: f64) {
        let s = &mut self.pair;
        s[0] += a;
        s[1] += a * a;
        s[2] += a * b;
        s[3] += r * a;
    }

    /// The pair's centred sums `(S̃_AA, S̃_AB, S̃_rA)`, times `σ²`.
    pub(super) fn pair_information(&self) -> (f64, f64, f64) {
        if self.w <= 1.0 {
            return (0.0, 0.0, 0.0);
        }
        let [sa, saa, sab, sra] = self.pair;
        (
            saa - sa * sa / self.w,
            sab - sa * self.sb / self.w,
            sra - self.sr * sa / self.w,
        )
    }

    pub(super) fn scale(&mut self, k: f64) {
        self.w *= k;
        self.sr *= k;
        self.sb *= k;
        self.sbb *= k;
        self.srb *= k;
    }

    /// `(S_BB − S_B²/W, −(S_rB − S_r S_B/W))`: the segment's precision and
    /// precision·mean of `ν`, times `σ²`.
    pub(super) fn information(&self) -> (f64, f64) {
        if self.w <= 1.0 {
            return (0.0, 0.0);
        }
        let p = self.sbb - self.sb * self.sb / self.w;
        if p <= 0.0 {
            return (0.0, 0.0);
        }
        (p, -(self.srb - self.sr * self.sb / self.w))
    }
}

/// A reading and the control applied after it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(super) struct Reading {
    pub(super) time: f64,
    pub(super) velocity: f64,
    pub(super) position: f64,
    pub(super) u: f64,
}

/// The evidence about `ν` so far: the memory of the adaptive estimate
/// (about twenty numbers).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Evidence {
    /// Precision and precision·mean of the closed segments, times `σ²`.
    pub(super) p: f64,
    pub(super) l: f64,
    pub(super) segment: Segment,
    pub(super) last: Option<Reading>,
    /// The filter of time-varying levels.
    pub(super) filter: Filter,
    /// The closed segments' pair information `(S̃_AA, S̃_AB, S̃_rA)`, times
    /// `σ²` (a mass known to a range).
    pub(super) pair: [f64; 3],
    /// The friction shape at the end of the last step that counted,
    /// `(velocity, f(velocity))`: the Simpson mean of the next step starts
    /// at that reading ([`Estimator::step_shape`](super::Estimator::step_shape)). Derived from the
    /// readings and used only for the same bits, so not serialized: a
    /// restored estimate evaluates it again, to the same bits.
    #[serde(skip)]
    pub(super) shape_at: Option<(f64, f64)>,
}
