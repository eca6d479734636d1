//! Aggregates and the markdown/JSON report.

use serde::Serialize;

use crate::metrics::Outcome;

/// One contender on one scenario group.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Row {
    /// Scenario group.
    pub group: String,
    /// Contender name.
    pub contender: String,
    /// `true` for a peer.
    pub peer: bool,
    /// Manoeuvres run.
    pub runs: usize,
    /// Manoeuvres not inside the tolerances at the end of the run.
    pub failures: usize,
    /// Mean `T/T*` over the settled manoeuvres, `T` the settling time.
    pub mean_ratio: f64,
    /// Worst `T/T*`.
    pub worst_ratio: f64,
    /// Share of manoeuvres with an overshoot beyond the position tolerance.
    pub overshoot_probability: f64,
    /// Largest overshoot beyond the tolerance (m).
    pub max_overshoot: f64,
    /// Mean overshoot over the manoeuvres that overshoot (m).
    pub mean_overshoot: f64,
    /// Mean and largest number of sign changes of `u` per manoeuvre.
    pub mean_sign_changes: f64,
    /// Largest number of sign changes.
    pub max_sign_changes: u32,
    /// Mean total variation of `u` per manoeuvre.
    pub mean_total_variation: f64,
    /// `true` when the drive chain makes the physical bound differ from
    /// `T*` (a dead time or a lag in the plant).
    pub chain: bool,
    /// Mean `T/T_bound` over the settled manoeuvres whose bound is known.
    pub mean_bound_ratio: f64,
    /// Worst `T/T_bound`.
    pub worst_bound_ratio: f64,
    /// The unit of length (`m`, or `rad` for the rotary axis).
    pub unit: String,
}

/// Aggregates the outcomes of one contender on one group.
pub fn row(group: &str, contender: &str, peer: bool, unit: &str, outcomes: &[Outcome]) -> Row {
    let n = outcomes.len();
    let arrived: Vec<f64> = outcomes.iter().filter_map(Outcome::ratio).collect();
    let bounded: Vec<f64> = outcomes.iter().filter_map(Outcome::bound_ratio).collect();
    let over: Vec<f64> = outcomes
        .iter()
        .map(|o| o.overshoot)
        .filter(|&o| o > 0.0)
        .collect();
    let mean = |v: &[f64]| {
        if v.is_empty() {
            f64::NAN
        } else {
            v.iter().sum::<f64>() / v.len() as f64
        }
    };
    Row {
        group: group.into(),
        contender: contender.into(),
        peer,
        runs: n,
        failures: outcomes.iter().filter(|o| !o.settled).count(),
        mean_ratio: mean(&arrived),
        worst_ratio: arrived.iter().copied().fold(f64::NAN, f64::max),
        overshoot_probability: over.len() as f64 / n as f64,
        max_overshoot: over.iter().copied().fold(0.0, f64::max),
        mean_overshoot: if over.is_empty() { 0.0 } else { mean(&over) },
        mean_sign_changes: outcomes
            .iter()
            .map(|o| f64::from(o.sign_changes))
            .sum::<f64>()
            / n as f64,
        max_sign_changes: outcomes.iter().map(|o| o.sign_changes).max().unwrap_or(0),
        mean_total_variation: outcomes.iter().map(|o| o.total_variation).sum::<f64>() / n as f64,
        chain: outcomes
            .iter()
            .any(|o| o.t_bound.is_some_and(|b| b != o.t_star)),
        mean_bound_ratio: mean(&bounded),
        worst_bound_ratio: bounded.iter().copied().fold(f64::NAN, f64::max),
        unit: unit.into(),
    }
}

fn num(x: f64, digits: usize) -> String {
    if x.is_nan() {
        "—".into()
    } else {
        format!("{x:.digits$}")
    }
}

/// The markdown tables, one per group, in the order of `rows`; groups
/// behind a drive chain also show `T/T_bound`.
pub fn markdown(rows: &[Row]) -> String {
    let mut out = String::new();
    let mut group = "";
    let mut chain = false;
    for r in rows {
        if r.group != group {
            group = &r.group;
            chain = rows.iter().any(|x| x.group == r.group && x.chain);
            let (bound, bound_align) = if chain {
                (" mean T/T_bound | worst T/T_bound |", " --: | --: |")
            } else {
                ("", "")
            };
            out.push_str(&format!(
                "\n### {group}\n\n| contender | runs | failures | mean T/T* | worst T/T* |{bound} P(overshoot) | max overshoot (m{}) | sign changes mean / max | total variation of u |\n| --- | --: | --: | --: | --: |{bound_align} --: | --: | --: | --: |\n",
                r.unit
            ));
        }
        let bound = if chain {
            format!(
                " {} | {} |",
                num(r.mean_bound_ratio, 4),
                num(r.worst_bound_ratio, 4)
            )
        } else {
            String::new()
        };
        out.push_str(&format!(
            "| {} | {} | {} | {} | {} |{bound} {} | {} | {} / {} | {} |\n",
            r.contender,
            r.runs,
            r.failures,
            num(r.mean_ratio, 4),
            num(r.worst_ratio, 4),
            num(r.overshoot_probability, 2),
            num(1e3 * r.max_overshoot, 1),
            num(r.mean_sign_changes, 1),
            r.max_sign_changes,
            num(r.mean_total_variation, 2),
        ));
    }
    out
}
