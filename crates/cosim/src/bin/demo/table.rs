//! The demo's table: time to target against the time-optimal oracle,
//! settling, overshoot, sign changes of `u`.

use std::fmt::Write as _;

use cosim::Trajectory;
use rtoc::control::oracle::{Mechanics, coulomb_constant};

use crate::figures::{Figure, Run};

/// One row.
pub struct Row {
    pub figure: String,
    pub run: String,
    /// The plant's level (its `nu` output at the start).
    pub nu: f64,
    pub nu_hat: f64,
    /// First time the controller reports `reached` (s).
    pub arrival: Option<f64>,
    /// The oracle's minimum time for the true level, without velocity limit (s).
    pub t_star: Option<f64>,
    /// `T_bound`: the least time of the same move behind the plant's drive
    /// chain at the true level (s); `None` without a chain (it is `T*`).
    pub t_bound: Option<f64>,
    pub limited: bool,
    /// Rest targets: the time from which the true state stays within the
    /// tolerances to the end of the run (`Some(None)`: it does not settle);
    /// `None` for a moving target.
    pub settled: Option<Option<f64>>,
    /// Largest excursion past the target position before arrival (m);
    /// `None` for a moving target, which is passed by design.
    pub overshoot: Option<f64>,
    /// Sign changes of `u` before arrival.
    pub sign_changes: usize,
    /// Steps with `0 < |u| < 1` before arrival.
    pub fractional: usize,
}

impl Row {
    pub fn new(fig: &Figure, run: &Run, tr: &Trajectory) -> Self {
        let s = &run.setup;
        let nu = tr.samples.first().map_or(f64::NAN, |p| p.nu);
        let mech = Mechanics {
            a_max: s.a_max(),
            shape: s.shape(),
            stiction: 1.0,
        };
        Self {
            figure: fig.paper.to_owned(),
            run: run.label.clone(),
            nu,
            nu_hat: s.nu_hat(),
            arrival: tr.arrival(),
            t_star: coulomb_constant(&mech, nu, s.start, s.target)
                .ok()
                .map(|o| o.t_arrival),
            t_bound: None,
            limited: s.limit.0 > 0.0,
            settled: (s.target.1 == 0.0).then(|| tr.settling(s.target.0, s.tolerance)),
            overshoot: (s.target.1 == 0.0).then(|| tr.overshoot(s.target.0)),
            sign_changes: tr.sign_changes(),
            fractional: tr.fractional_steps(),
        }
    }

    fn cells(&self) -> [String; COLUMNS] {
        let opt = |x: Option<f64>| x.map_or("-".to_owned(), |x| format!("{x:.3}"));
        let ratio = match (self.arrival, self.t_star) {
            (Some(t), Some(ts)) if ts > 0.0 => format!("{:.3}", t / ts),
            _ => "-".to_owned(),
        };
        [
            self.figure.clone(),
            self.run.clone(),
            format!("{:.3}", self.nu),
            format!("{:.3}", self.nu_hat),
            opt(self.arrival),
            format!(
                "{}{}",
                opt(self.t_star),
                if self.limited { " †" } else { "" }
            ),
            ratio,
            match self.settled {
                Some(Some(t)) => format!("{t:.3}"),
                Some(None) => "no".to_owned(),
                None => "-".to_owned(),
            },
            opt(self.t_bound),
            match (self.settled, self.t_bound) {
                (Some(Some(t)), Some(tb)) if tb > 0.0 => format!("{:.3}", t / tb),
                _ => "-".to_owned(),
            },
            self.overshoot.map_or("-".to_owned(), |x| format!("{x:.4}")),
            self.sign_changes.to_string(),
            self.fractional.to_string(),
        ]
    }
}

const COLUMNS: usize = 13;

const HEADER: [&str; COLUMNS] = [
    "figure",
    "run",
    "nu",
    "nu_hat",
    "T (s)",
    "T* (s)",
    "T/T*",
    "settled (s)",
    "T_bound (s)",
    "settled/T_bound",
    "overshoot (m)",
    "sign changes of u",
    "steps with 0<|u|<1",
];

const NOTE: &str = "T = first time the controller reports `reached`; T* = the time-optimal \
oracle for the true level (rtoc::control::oracle), † = without the velocity limit (a bound, not \
reachable); T_bound = the least time of the same move behind the plant's drive chain at the true \
level (rtoc::control::oracle::chain_bound: no controller settles sooner than about T_bound); settled = from when the true state stays within the controller's tolerances (1 mm and \
1 mm/s unless stated) of a rest target to the end of the run (no = it does not); overshoot and sign \
changes up to arrival (or the end).";

/// A fixed-width text table for the terminal.
pub fn text(rows: &[Row]) -> String {
    let cells: Vec<[String; COLUMNS]> = rows.iter().map(Row::cells).collect();
    let width = |i: usize| {
        cells
            .iter()
            .map(|c| c[i].chars().count())
            .chain([HEADER[i].len()])
            .max()
            .unwrap_or(0)
    };
    let widths: Vec<usize> = (0..COLUMNS).map(width).collect();
    let line = |c: &[String]| {
        let mut s = String::new();
        for (i, (cell, w)) in c.iter().zip(&widths).enumerate() {
            let pad = w - cell.chars().count();
            if i < 2 {
                let _ = write!(s, "{cell}{}  ", " ".repeat(pad));
            } else {
                let _ = write!(s, "{}{cell}  ", " ".repeat(pad));
            }
        }
        s.trim_end().to_owned()
    };
    let mut out = line(&HEADER.map(str::to_owned));
    out.push('\n');
    out.push_str(&"-".repeat(widths.iter().sum::<usize>() + 2 * (COLUMNS - 1)));
    out.push('\n');
    for c in &cells {
        out.push_str(&line(c));
        out.push('\n');
    }
    out.push_str(NOTE);
    out.push('\n');
    out
}

/// The same as a Markdown table.
pub fn markdown(rows: &[Row]) -> String {
    let row = |cells: &[String]| {
        let cells: Vec<String> = cells.iter().map(|c| c.replace('|', "\\|")).collect();
        format!("| {} |\n", cells.join(" | "))
    };
    let mut out = row(&HEADER.map(str::to_owned));
    out.push_str(&format!("|{}\n", " --- |".repeat(COLUMNS)));
    for r in rows {
        out.push_str(&row(&r.cells()));
    }
    out.push('\n');
    out.push_str(NOTE);
    out.push('\n');
    out
}
