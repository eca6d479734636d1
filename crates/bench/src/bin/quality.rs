//! `cargo xtask bench` (quality part): runs every contender on the standard
//! scenario set and the actuator-lag set, and writes
//! `target/bench/quality.md` and `target/bench/quality.json`.

use std::collections::BTreeMap;
use std::time::Instant;

use bench::contender::{Contender, Kind};
use bench::metrics::{Outcome, run, t_star};
use bench::peers::{Pid, Ptos};

use bench::report::{Row, markdown, row};
use bench::scenario::{
    LOAD_GROUP, LevelSpec, SERVO_GROUPS, SERVO_LOAD_GROUPS, SERVO_MISTOLD, SERVO_OTHER_GROUPS,
    Scenario, drive_loop, lagged, load_range, servo_axis, servo_load_range, servo_other_grid,
    standard,
};
use rayon::prelude::*;
use rtoc::control::controller::Actuator;
use rtoc::control::decision::Rule;
use rtoc::control::law::Structure;

const NOMINAL: f64 = 0.3;

/// Mean T/T* on the rest-to-rest moves at step `h` with the given levels,
/// or `inf` when a move does not settle.
fn tuning_score(c: &Contender, h: f64, levels: &[f64]) -> f64 {
    let moves: Vec<Scenario> = standard()
        .into_iter()
        .filter(|s| {
            s.group.starts_with("rest-to-rest")
                && s.h == h
                && levels.iter().any(|&nu| s.level == LevelSpec::Constant(nu))
        })
        .collect();
    let mut sum = 0.0;
    for s in &moves {
        let o = run(c, s, t_star(s));
        match o.ratio() {
            Some(r) => sum += r,
            _ => return f64::INFINITY,
        }
    }
    sum / moves.len() as f64
}

/// The peers tuned at step `h`.
#[derive(Clone, Copy, Debug, serde::Serialize)]
struct Tuned {
    ptos: Ptos,
    ptos_support: Ptos,
    pid: Pid,
}

fn ptos_grid(nominals: &[f64]) -> Vec<Ptos> {
    let mut v = Vec::new();
    for &nu_nom in nominals {
        for alpha in [0.6, 0.7, 0.8, 0.9, 0.95] {
            for w in [5.0, 10.0, 20.0, 40.0, 80.0f64] {
                v.push(Ptos {
                    a_max: 1.0,
                    nu_nom,
                    alpha,
                    k1: w * w,
                });
            }
        }
    }
    v
}

fn best_ptos(grid: &[Ptos], h: f64, levels: &[f64]) -> (f64, Ptos) {
    grid.par_iter()
        .map(|p| {
            let c = Contender {
                name: String::new(),
                kind: Kind::Ptos(*p),
                peer: true,
                told: true,
                told_load: true,
            };
            (tuning_score(&c, h, levels), *p)
        })
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .expect("non-empty grid")
}

/// The best PTOS (on the nominal level, and over the support) and PID (on
/// the nominal level) on their grids for step `h`.
fn tune(h: f64) -> Tuned {
    let (score, ptos) = best_ptos(&ptos_grid(&[NOMINAL]), h, &[NOMINAL]);
    let (score_s, ptos_support) =
        best_ptos(&ptos_grid(&[0.2, 0.25, 0.3]), h, &bench::scenario::LEVELS);
    println!(
        "tuned at h = {} ms: PTOS on nu = {NOMINAL}: alpha = {}, k1 = {} (mean T/T* {score:.4}); \
         PTOS over the support: nu_nom = {}, alpha = {}, k1 = {} (mean T/T* {score_s:.4})",
        h * 1e3,
        ptos.alpha,
        ptos.k1,
        ptos_support.nu_nom,
        ptos_support.alpha,
        ptos_support.k1
    );
    let pid: Vec<Pid> = [1.0, 2.0, 3.0, 5.0, 8.0, 12.0, 20.0, 40.0]
        .iter()
        .flat_map(|&omega| {
            [0.7, 1.0, 1.5, 2.0].map(|zeta| Pid {
                a_max: 1.0,
                nu_nom: NOMINAL,
                omega,
                zeta,
                integral: 0.0,
            })
        })
        .collect();
    let best_pid = pid
        .par_iter()
        .map(|p| {
            let c = Contender {
                name: String::new(),
                kind: Kind::Pid(*p),
                peer: true,
                told: true,
                told_load: true,
            };
            (tuning_score(&c, h, &[NOMINAL]), *p)
        })
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .expect("non-empty grid");
    println!(
        "tuned at h = {} ms: PID on nu = {NOMINAL}: omega = {}, zeta = {} (mean T/T* {:.4})",
        h * 1e3,
        best_pid.1.omega,
        best_pid.1.zeta,
        best_pid.0
    );
    Tuned {
        ptos,
        ptos_support,
        pid: best_pid.1,
    }
}

fn lag_contenders(t: Tuned) -> Vec<Contender> {
    let bayes = Rule::Bayes { p: 1.0, q: 1.0 };
    let mut v = vec![
        Contender::closed(
            "bang-bang, Bayes",
            Structure::BangBang,
            Actuator::Proportional,
            bayes,
            0.0,
        ),
        Contender::closed(
            "bang-bang, minimax no overshoot",
            Structure::BangBang,
            Actuator::Proportional,
            Rule::MinimaxNoOvershoot,
            0.0,
        ),
    ];
    for off in [0.05, 0.1, 0.2, 0.3] {
        v.push(Contender::closed(
            &format!("continuous (Ex. 12), Bayes, offset {off}"),
            Structure::Continuous,
            Actuator::Proportional,
            bayes,
            off,
        ));
    }
    for off in [0.05, 0.1, 0.2, 0.3] {
        v.push(Contender::closed(
            &format!("boundary layer, minimax no overshoot, offset {off}"),
            Structure::BoundaryLayer,
            Actuator::Proportional,
            Rule::MinimaxNoOvershoot,
            off,
        ));
    }
    v.extend(peers(t));
    v
}

/// The drive loop's contenders: the boundary layer and the bang-bang with
/// the minimax estimate, told the chain and not told, and the peers (PTOS
/// and the friction-blind bang-bang, given the state estimator where the
/// readings are noisy).
fn drive_contenders(t: Tuned) -> Vec<Contender> {
    let bl = Contender::closed(
        "boundary layer, minimax no overshoot, offset 0.1",
        Structure::BoundaryLayer,
        Actuator::Proportional,
        Rule::MinimaxNoOvershoot,
        0.1,
    );
    let bb = Contender::closed(
        "bang-bang, minimax no overshoot",
        Structure::BangBang,
        Actuator::Proportional,
        Rule::MinimaxNoOvershoot,
        0.0,
    );
    let blind = Contender::standard()
        .into_iter()
        .find(|c| c.name == "peer: friction-blind bang-bang (nu_hat = 0)")
        .expect("a standard peer");
    let ptos = peers(t).swap_remove(1);
    vec![
        bl.clone(),
        bb.clone(),
        bl.not_told(),
        bb.not_told(),
        ptos,
        blind,
    ]
}

/// The drive loop's contenders for a scenario: with a velocity sensor also
/// the adaptive estimate (its likelihood is of the velocity readings).
fn drive_contenders_for(t: Tuned, sc: &Scenario) -> Vec<Contender> {
    let mut cs = drive_contenders(t);
    if sc.told.velocity_input {
        cs.extend(
            Contender::standard()
                .into_iter()
                .filter(|c| matches!(c.kind, Kind::Adaptive { .. })),
        );
    }
    cs
}

/// The peers besides the friction-blind bang-bang.
fn peers(t: Tuned) -> Vec<Contender> {
    vec![
        Contender {
            name: "peer: PTOS (Workman), tuned on nu = 0.3".into(),
            kind: Kind::Ptos(t.ptos),
            peer: true,
            told: true,
            told_load: true,
        },
        Contender {
            name: "peer: PTOS (Workman), tuned over the support".into(),
            kind: Kind::Ptos(t.ptos_support),
            peer: true,
            told: true,
            told_load: true,
        },
        Contender {
            name: "peer: saturated PID, tuned on nu = 0.3".into(),
            kind: Kind::Pid(t.pid),
            peer: true,
            told: true,
            told_load: true,
        },
    ]
}

/// `QUALITY_ONLY=<text>`: only the controller's contenders whose name
/// contains the text, on the standard set, without the peers' tuning (for
/// working on one contender).
fn only(filter: &str) -> Vec<(Contender, Scenario)> {
    let mut jobs = Vec::new();
    for sc in standard() {
        for c in Contender::standard() {
            if !c.peer && c.name.contains(filter) && c.applies(&sc) {
                jobs.push((c, sc.clone()));
            }
        }
    }
    jobs
}

/// The order of the groups in the report.
const GROUPS: [&str; 18] = [
    "rest-to-rest, 1 ms",
    "moving start, 1 ms",
    "rest-to-rest, 10 ms",
    "moving start, 10 ms",
    "moving target, 1 ms",
    "ou and position processes, 1 ms",
    "Stribeck, rest-to-rest, 1 ms",
    "lag 5 ms",
    "lag 20 ms",
    "lag 50 ms",
    "drive: velocity noise 1 mm/s, position noise 1 um",
    "drive: encoder 10 um, no velocity sensor",
    "drive: dead time 5 ms",
    "drive: dead time 10 ms",
    "drive: lag 20 ms",
    "drive: lag 50 ms",
    "drive: lag 50 ms, told 35 ms",
    "drive: dead time 10 ms + lag 20 ms + noise + encoder 1 um",
];

/// One row per (group, contender), in the order of first appearance, the
/// groups then ordered by `groups` (a group not listed goes last).
fn rows(jobs: &[(Contender, Scenario)], outcomes: &[Outcome], groups: &[&str]) -> Vec<Row> {
    let mut order: Vec<(String, String, bool, &str)> = Vec::new();
    let mut by: BTreeMap<(String, String), Vec<Outcome>> = BTreeMap::new();
    for ((c, s), o) in jobs.iter().zip(outcomes) {
        let k = (s.group.to_string(), c.name.clone());
        if !by.contains_key(&k) {
            order.push((k.0.clone(), k.1.clone(), c.peer, s.unit));
        }
        by.entry(k).or_default().push(o.clone());
    }
    order.sort_by_key(|(g, ..)| groups.iter().position(|x| x == g).unwrap_or(groups.len()));
    order
        .iter()
        .map(|(g, c, peer, unit)| row(g, c, *peer, unit, &by[&(g.clone(), c.clone())]))
        .collect()
}

/// The servo axis' contenders: the adaptive estimate (bang-bang and the
/// boundary layer, minimax no overshoot; Bayes) and, with exact readings,
/// the minimax estimate without adaptation.
fn servo_contenders(sc: &Scenario) -> Vec<Contender> {
    let mut cs: Vec<Contender> = Contender::standard()
        .into_iter()
        .filter(|c| matches!(c.kind, Kind::Adaptive { .. }))
        .collect();
    if !sc.told.needs_filter() {
        cs.push(Contender::closed(
            "boundary layer, minimax no overshoot, offset 0.1",
            Structure::BoundaryLayer,
            Actuator::Proportional,
            Rule::MinimaxNoOvershoot,
            0.1,
        ));
        cs.push(Contender::closed(
            "bang-bang, minimax no overshoot",
            Structure::BangBang,
            Actuator::Proportional,
            Rule::MinimaxNoOvershoot,
            0.0,
        ));
    }
    cs
}

/// The contenders of a load known to a range: the adaptive estimate (over
/// the pair), the minimax estimate over the box (bang-bang and the
/// boundary layer), and both told the mass only, as if it were known.
fn load_contenders() -> Vec<Contender> {
    let adaptive: Vec<Contender> = Contender::standard()
        .into_iter()
        .filter(|c| matches!(c.kind, Kind::Adaptive { .. }))
        .collect();
    let bb = Contender::closed(
        "bang-bang, minimax no overshoot",
        Structure::BangBang,
        Actuator::Proportional,
        Rule::MinimaxNoOvershoot,
        0.0,
    );
    let bl = Contender::closed(
        "boundary layer, minimax no overshoot, offset 0.1",
        Structure::BoundaryLayer,
        Actuator::Proportional,
        Rule::MinimaxNoOvershoot,
        0.1,
    );
    let mut cs = adaptive.clone();
    cs.extend([bb.clone(), bl]);
    cs.push(adaptive[0].clone().not_told_load());
    cs.push(bb.not_told_load());
    cs
}

/// Every job of a load known to a range: the ideal loop, and the servo
/// axis behind its chains (the adaptive estimate, told the support and
/// not).
fn load_jobs() -> Vec<(Contender, Scenario)> {
    let mut jobs = Vec::new();
    for sc in load_range() {
        for c in load_contenders() {
            jobs.push((c, sc.clone()));
        }
    }
    for sc in servo_load_range() {
        let adaptive: Vec<Contender> = Contender::standard()
            .into_iter()
            .filter(|c| matches!(c.kind, Kind::Adaptive { .. }))
            .collect();
        let blind = adaptive[0].clone().not_told_load();
        for c in adaptive.into_iter().chain([blind]) {
            jobs.push((c, sc.clone()));
        }
    }
    jobs
}

/// The groups of a load known to a range in the report's order.
fn load_groups() -> Vec<&'static str> {
    [LOAD_GROUP].into_iter().chain(SERVO_LOAD_GROUPS).collect()
}

/// The servo contenders on every scenario of a servo grid.
fn servo_jobs(grid: Vec<Scenario>) -> Vec<(Contender, Scenario)> {
    grid.into_iter()
        .flat_map(|sc| {
            servo_contenders(&sc)
                .into_iter()
                .map(move |c| (c, sc.clone()))
        })
        .collect()
}

/// The servo axis' groups in the report's order.
fn servo_groups() -> Vec<&'static str> {
    SERVO_GROUPS
        .iter()
        .flatten()
        .copied()
        .chain([SERVO_MISTOLD])
        .collect()
}

fn main() {
    let started = Instant::now();
    if let Ok(filter) = std::env::var("QUALITY_ONLY") {
        let jobs = only(&filter);
        let outcomes: Vec<Outcome> = jobs.par_iter().map(|(c, s)| run(c, s, t_star(s))).collect();
        println!("{}", markdown(&rows(&jobs, &outcomes, &[])));
        if std::env::var("QUALITY_WORST").is_ok() {
            for ((c, s), o) in jobs.iter().zip(&outcomes) {
                if o.ratio().is_none_or(|r| r > 1.01) || o.overshoot > 0.0 {
                    println!("{} | {} | {:?}", c.name, s.label(), o);
                }
            }
        }
        return;
    }
    if std::env::var("QUALITY_LOAD").is_ok() {
        // the groups of a load known to a range alone
        let jobs = load_jobs();
        let outcomes: Vec<Outcome> = jobs.par_iter().map(|(c, s)| run(c, s, t_star(s))).collect();
        println!("{}", markdown(&rows(&jobs, &outcomes, &load_groups())));
        if let Ok(name) = std::env::var("QUALITY_WORST") {
            for ((c, s), o) in jobs.iter().zip(&outcomes) {
                let bad = o.ratio().is_none_or(|r| r > 1.01) || o.overshoot > 0.0;
                if c.name.contains(&name) && (bad || o.sign_changes > 3) {
                    println!("{} | {} mass={} | {:?}", c.name, s.label(), s.mass, o);
                }
            }
        }
        return;
    }
    if let Ok(which) = std::env::var("QUALITY_SERVO") {
        // the servo-axis groups alone; `QUALITY_SERVO=other`: the axes off
        // the benchmark's grid
        let other = which == "other";
        let jobs = servo_jobs(if other {
            servo_other_grid()
        } else {
            servo_axis()
        });
        let outcomes: Vec<Outcome> = jobs.par_iter().map(|(c, s)| run(c, s, t_star(s))).collect();
        let groups: Vec<&str> = if other {
            SERVO_OTHER_GROUPS.iter().flatten().copied().collect()
        } else {
            servo_groups()
        };
        println!("{}", markdown(&rows(&jobs, &outcomes, &groups)));
        if let Ok(name) = std::env::var("QUALITY_WORST") {
            for ((c, s), o) in jobs.iter().zip(&outcomes) {
                if c.name.contains(&name) && o.bound_ratio().is_none_or(|r| r > 1.03) {
                    println!("{} | {} | {:?}", c.name, s.label(), o);
                }
            }
        }
        return;
    }
    if std::env::var("QUALITY_DRIVE").is_ok() {
        // the drive-loop groups alone (peers tuned at 1 ms)
        let t = tune(1e-3);
        let jobs: Vec<(Contender, Scenario)> = drive_loop()
            .into_iter()
            .flat_map(|sc| {
                drive_contenders_for(t, &sc)
                    .into_iter()
                    .map(move |c| (c, sc.clone()))
            })
            .collect();
        let outcomes: Vec<Outcome> = jobs.par_iter().map(|(c, s)| run(c, s, t_star(s))).collect();
        println!("{}", markdown(&rows(&jobs, &outcomes, &[])));
        if let Ok(name) = std::env::var("QUALITY_WORST") {
            for ((c, s), o) in jobs.iter().zip(&outcomes) {
                if c.name.contains(&name) && o.ratio().is_none_or(|r| r > 1.01) {
                    println!("{} | {} | {:?}", c.name, s.label(), o);
                }
            }
        }
        return;
    }
    let tuned: BTreeMap<u64, Tuned> = [1e-3, 1e-2]
        .iter()
        .map(|&h| ((h * 1e6) as u64, tune(h)))
        .collect();
    let key = |h: f64| (h * 1e6) as u64;
    let mut jobs: Vec<(Contender, Scenario)> = Vec::new();
    for sc in standard() {
        let t = tuned[&key(sc.h)];
        for c in Contender::standard().into_iter().chain(peers(t)) {
            if c.applies(&sc) {
                jobs.push((c, sc.clone()));
            }
        }
    }
    for sc in lagged() {
        let t = tuned[&key(sc.h)];
        for c in lag_contenders(t) {
            if c.applies(&sc) {
                jobs.push((c, sc.clone()));
            }
        }
    }
    for sc in drive_loop() {
        let t = tuned[&key(sc.h)];
        for c in drive_contenders_for(t, &sc) {
            if c.applies(&sc) {
                jobs.push((c, sc.clone()));
            }
        }
    }
    jobs.extend(servo_jobs(servo_axis()));
    jobs.extend(load_jobs());
    println!("{} manoeuvres", jobs.len());
    let outcomes: Vec<Outcome> = jobs.par_iter().map(|(c, s)| run(c, s, t_star(s))).collect();
    let groups: Vec<&str> = GROUPS
        .into_iter()
        .chain(servo_groups())
        .chain(load_groups())
        .collect();
    let rows = rows(&jobs, &outcomes, &groups);
    let md = markdown(&rows);
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/bench");
    std::fs::create_dir_all(&dir).expect("target/bench");
    std::fs::write(dir.join("quality.md"), &md).expect("write quality.md");
    let detail: Vec<serde_json::Value> = jobs
        .iter()
        .zip(&outcomes)
        .map(|((c, s), o)| serde_json::json!({ "contender": c.name, "scenario": s, "outcome": o }))
        .collect();
    let json = serde_json::json!({
        "tuning": tuned.iter().map(|(h, t)| serde_json::json!({"h_us": h, "peers": t})).collect::<Vec<_>>(),
        "rows": rows,
        "runs": detail,
    });
    std::fs::write(
        dir.join("quality.json"),
        serde_json::to_string_pretty(&json).expect("json"),
    )
    .expect("write quality.json");
    println!("{md}");
    println!(
        "wrote target/bench/quality.md and quality.json ({} manoeuvres in {:.1} s)",
        jobs.len(),
        started.elapsed().as_secs_f64()
    );
}
