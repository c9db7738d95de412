//! Cycle-mix explorer for the constant-coefficient Poisson problem of the
//! poisson bench (issue 9): `mg_mix N[,N..] ROUNDS VARIANT...`, each
//! variant `V|F/pre,post/omega[/fmg=pre,post][/fin=pre,post]` (`fmg`:
//! [`MultigridConfig::fmg_sweeps`], `fin`:
//! [`MultigridConfig::fmg_finest_sweeps`]). Prints, per grid and variant,
//! the solve from zero to 1e-8 (ms, iterations, final relative residual, mean and last-cycle
//! residual factor, sweq), the FMG pass (ms,
//! sweq, algebraic error over discretisation error) and faer's analyse +
//! factor + solve over the solve. Rounds alternate over the variants and
//! keep each one's best time (a shared, noisy machine); sweq = time / one
//! red-black sweep of the fine grid, the bench's unit, timed in every round.

use solver::linear::direct::Direct;
use solver::linear::multigrid::{Cycle, Multigrid, MultigridConfig};
use solver::linear::{LinearSolver, SolveOptions};

#[path = "../benches/common/mod.rs"]
mod common;
use common::{best_time, opts, rel_diff, unit_square_poisson, UnitSquarePoisson};

fn parse_pair(s: &str) -> (usize, usize) {
    let (a, b) = s.split_once(',').expect("pre,post");
    (a.parse().expect("pre"), b.parse().expect("post"))
}

fn parse(spec: &str) -> MultigridConfig {
    let mut t = spec.split('/');
    let cycle = match t.next() {
        Some("F") => Cycle::F,
        Some("V") => Cycle::V,
        other => panic!("cycle V or F, got {other:?}"),
    };
    let (pre, post) = parse_pair(t.next().expect("pre,post"));
    let omega: f64 = t.next().map_or(1.0, |s| s.parse().expect("omega"));
    let mut c = MultigridConfig {
        cycle,
        pre_sweeps: pre,
        post_sweeps: post,
        red_over_relaxation: omega,
        ..Default::default()
    };
    for kv in t {
        let (k, v) = kv.split_once('=').expect("key=value");
        match k {
            "fmg" => c.fmg_sweeps = Some(parse_pair(v)),
            "fin" => c.fmg_finest_sweeps = Some(parse_pair(v)),
            _ => panic!("unknown key {k}"),
        }
    }
    c
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    faer::set_global_parallelism(faer::Par::Seq);
    let sizes: Vec<usize> = a[1].split(',').map(|v| v.parse().expect("n")).collect();
    let rounds: usize = a[2].parse().expect("rounds");
    let specs = &a[3..];
    for &n in &sizes {
        let UnitSquarePoisson { op, b, exact, .. } = unit_square_poisson(n);
        let cells = op.len();
        let mut xd = vec![0.0; cells];
        let t_faer = best_time(0.0, 1, || {
            let mut d = Direct::new();
            d.solve(&op, &b, &mut xd, &opts(1)).unwrap();
        });
        let e_disc = rel_diff(&xd, exact.as_slice());
        let mut unit = Multigrid::new(MultigridConfig::default());
        let mut solvers: Vec<Multigrid> = specs.iter().map(|s| Multigrid::new(parse(s))).collect();
        let mut best = vec![(f64::INFINITY, f64::INFINITY); specs.len()];
        let mut its = vec![(0, 0.0, 0.0, 0.0); specs.len()];
        let mut ratio = vec![0.0; specs.len()];
        let mut sweep = f64::INFINITY;
        let mut x = vec![0.0; cells];
        let o: SolveOptions = opts(100);
        for _ in 0..rounds {
            unit.smooth(&op, &b, &mut x, 1).unwrap();
            let t1 = best_time(0.1, 3, || unit.smooth(&op, &b, &mut x, 1).unwrap());
            let t21 = best_time(0.2, 3, || unit.smooth(&op, &b, &mut x, 21).unwrap());
            sweep = sweep.min(((t21 - t1) / 20.0).max(1e-12));
            for (v, mg) in solvers.iter_mut().enumerate() {
                x.iter_mut().for_each(|v| *v = 0.0);
                let st = mg.solve(&op, &b, &mut x, &o).unwrap();
                let h = mg.residual_history();
                let last = h[h.len() - 1] / h[h.len() - 2];
                its[v] = (
                    st.iterations,
                    st.relative_residual(),
                    st.convergence_factor(),
                    last,
                );
                let ts = best_time(0.2, 2, || {
                    x.iter_mut().for_each(|v| *v = 0.0);
                    mg.solve(&op, &b, &mut x, &o).unwrap();
                });
                let tf = best_time(0.1, 2, || mg.full_multigrid(&op, &b, &mut x).unwrap());
                ratio[v] = rel_diff(&x, &xd) / e_disc;
                best[v] = (best[v].0.min(ts), best[v].1.min(tf));
            }
        }
        println!(
            "{n}^2: sweep {:.2} ns/cell, faer {:.1} ms, |e_disc| {e_disc:.3e}",
            sweep / cells as f64 * 1e9,
            t_faer * 1e3
        );
        println!(
            "{:>36} | {:>8} {:>3} {:>8} {:>6} {:>6} {:>6} {:>7} | {:>7} {:>6} {:>6}",
            "variant",
            "solve ms",
            "it",
            "resid",
            "mean",
            "last",
            "sweq",
            "faer/x",
            "FMG ms",
            "sweq",
            "alg/disc"
        );
        for (v, s) in specs.iter().enumerate() {
            println!(
                "{:>36} | {:>8.2} {:>3} {:>8.1e} {:>6.3} {:>6.3} {:>6.1} {:>7.1} | {:>7.2} {:>6.1} {:>6.3}",
                s,
                best[v].0 * 1e3,
                its[v].0,
                its[v].1,
                its[v].2,
                its[v].3,
                best[v].0 / sweep,
                t_faer / best[v].0,
                best[v].1 * 1e3,
                best[v].1 / sweep,
                ratio[v]
            );
        }
    }
}
