//! `tribobed demo`: the electrostatics unit on a charged bed of glass beads.
//!
//! A planar slab of a fluidized-bed column (scene A-like: width 0.1 m, height
//! 0.5 m, grounded walls left and right, zero-gradient inlet and outlet), with
//! a uniform bed of MGB glass beads (rho 2476.1 kg/m^3, d 264 um) at
//! alpha_s = 0.4164 up to 0.247 m and gas above, charged uniformly at
//! chi = -0.222 uC/kg (q_s = rho_s chi). Solves physics.md sec. 2 and writes
//! into the output folder:
//!
//! - `phi.csv`: one row per cell, `x_m,z_m,phi_V,Ex_V_per_m,Ez_V_per_m,alpha`;
//! - `wall_field.csv`: `side,z_m,En_V_per_m` (outward normal field per wall face);
//! - `phi.png`: phi as a heat map with a colour bar.
//!
//! Every file is written to a temporary name and renamed into place. The
//! default permittivity is Bruggeman with glass eps_p = 6 in air (the linear
//! fit of Tan et al. gives eps_m = 0.80 < 1 in the gas above the bed). The 6
//! is an assumed value (`materials::glass`), given neither by the source nor
//! by physics.md; the electrostatics unit and the scenes use the linear fit.

use anyhow::{bail, Context, Result};
use atomic_write::csv_file;
use electrostatics::{
    charge_density_from_charge_per_mass, Backend, ElectrostaticsConfig, ElectrostaticsModel,
    PermittivityModel, VACUUM_PERMITTIVITY,
};
use orchestrator::number::num;
use solver::{Boundaries, Geometry, Grid, Side};
use std::path::PathBuf;
use std::time::Instant;

/// Largest --nx and --nz (the electrostatics unit's limit per side).
pub const MAX_CELLS_PER_SIDE: usize = 4096;

/// Bytes per cell besides the model: the alpha and charge arrays (f64
/// each; phi.csv is streamed to its file, not held).
const INPUT_BYTES_PER_CELL: u64 = 16;

/// Mixture permittivity model (physics.md sec. 2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Permittivity {
    /// Bruggeman effective medium with --eps-particle in air (eps_g 1.0006).
    Bruggeman,
    /// Tan et al. (2018) linear fit eps_m = 4.2264 a_p + 0.7976 (dense range only).
    LinearFit,
    /// eps_m = --eps-constant everywhere.
    Constant,
}

/// Linear solver for the Poisson system.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum LinearBackend {
    /// Unpreconditioned conjugate gradients.
    Cg,
    /// Geometric multigrid V-cycles.
    Multigrid,
    /// Geometric multigrid, an FMG pass first, then V-cycles (the
    /// electrostatics unit's default).
    MultigridFmg,
    /// Conjugate gradients preconditioned by a multigrid V-cycle.
    MultigridCg,
    /// faer sparse Cholesky.
    Direct,
}

impl LinearBackend {
    fn backend(self) -> Backend {
        match self {
            LinearBackend::Cg => Backend::Cg,
            LinearBackend::Multigrid => Backend::Multigrid,
            LinearBackend::MultigridFmg => Backend::MultigridFmg,
            LinearBackend::MultigridCg => Backend::MultigridCg,
            LinearBackend::Direct => Backend::Direct,
        }
    }
}

/// Arguments of `tribobed demo`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output folder for phi.csv, wall_field.csv and phi.png (created if missing).
    #[arg(long, value_name = "DIR", default_value = "out/demo")]
    pub out: PathBuf,
    /// Cells across the width (x), 1 to 4096.
    #[arg(long, default_value_t = 40)]
    pub nx: usize,
    /// Cells along the height (z), 1 to 4096.
    #[arg(long, default_value_t = 200)]
    pub nz: usize,
    /// Slab width between the grounded walls [m].
    #[arg(long, value_name = "M", default_value_t = 0.1)]
    pub width: f64,
    /// Domain height [m].
    #[arg(long, value_name = "M", default_value_t = 0.5)]
    pub height: f64,
    /// Height of the bed surface [m].
    #[arg(long, value_name = "M", default_value_t = 0.247)]
    pub bed_height: f64,
    /// Solid volume fraction alpha_s in the bed [-].
    #[arg(long, default_value_t = 0.4164)]
    pub alpha: f64,
    /// Particle density rho_s [kg/m^3] (MGB glass beads).
    #[arg(long, value_name = "KG_PER_M3", default_value_t = materials::powders::MGB.density)]
    pub density: f64,
    /// Charge per mass chi [uC/kg] (negative: glass beads charge negatively).
    #[arg(long, value_name = "UC_PER_KG", default_value_t = -0.222, allow_hyphen_values = true)]
    pub charge_per_mass: f64,
    /// Mixture permittivity model.
    #[arg(long, value_enum, default_value_t = Permittivity::Bruggeman)]
    pub permittivity: Permittivity,
    /// Particle relative permittivity for Bruggeman [-] (default 6: an assumed value for glass, not from the source).
    #[arg(long, default_value_t = materials::glass::RELATIVE_PERMITTIVITY)]
    pub eps_particle: f64,
    /// Relative permittivity for --permittivity constant [-].
    #[arg(long, default_value_t = 2.5)]
    pub eps_constant: f64,
    /// Linear solver (default: the electrostatics unit's).
    #[arg(long, value_enum, default_value_t = LinearBackend::MultigridFmg)]
    pub backend: LinearBackend,
    /// Relative residual of the linear solve [-] (default: the electrostatics unit's).
    #[arg(long, default_value_t = ElectrostaticsConfig::default().rel_tol)]
    pub tol: f64,
}

/// Runs the demo.
pub fn exec(args: Args) -> Result<()> {
    let start = Instant::now();
    if !(args.alpha.is_finite() && (0.0..=1.0).contains(&args.alpha)) {
        bail!("--alpha must be in [0, 1], got {}", num(args.alpha));
    }
    if !(args.bed_height.is_finite() && args.bed_height >= 0.0) {
        bail!("--bed-height must be >= 0 m, got {}", num(args.bed_height));
    }
    if !(args.density.is_finite() && args.density > 0.0) {
        bail!("--density must be positive, got {}", num(args.density));
    }
    if !args.charge_per_mass.is_finite() {
        bail!(
            "--charge-per-mass must be finite, got {}",
            num(args.charge_per_mass)
        );
    }
    // The grid limit of the electrostatics unit, and the memory the solve
    // and the CSV text would need, before anything of that size exists.
    for (flag, n) in [("--nx", args.nx), ("--nz", args.nz)] {
        if n == 0 || n > MAX_CELLS_PER_SIDE {
            bail!("{flag} must be in 1..={MAX_CELLS_PER_SIDE}, got {n}");
        }
    }
    let cells = (args.nx * args.nz) as u64;
    fmu_glue::memory_budget::check(
        &format!("demo on {} x {} cells", args.nx, args.nz),
        electrostatics::memory::model_bytes_with(
            args.nx as u64,
            args.nz as u64,
            1,
            &args.backend.backend(),
        )
        .saturating_add(cells.saturating_mul(INPUT_BYTES_PER_CELL)),
    )
    .map_err(anyhow::Error::msg)?;
    let grid = Grid::uniform(
        Geometry::Planar,
        args.nx,
        args.nz,
        args.width,
        args.height,
        Boundaries::column(),
    )
    .context("building the grid")?;
    let permittivity = match args.permittivity {
        Permittivity::Bruggeman => PermittivityModel::Bruggeman {
            eps_particle: args.eps_particle,
            eps_gas: electrostatics::permittivity::AIR_PERMITTIVITY,
        },
        Permittivity::LinearFit => PermittivityModel::LinearFit,
        Permittivity::Constant => PermittivityModel::Constant(args.eps_constant),
    };
    let config = ElectrostaticsConfig {
        permittivity,
        backend: args.backend.backend(),
        rel_tol: args.tol,
        ..ElectrostaticsConfig::default()
    };
    let mut model = ElectrostaticsModel::new(grid.clone(), config)?;
    // The bed's eps_m for the 1-D slab estimates printed beside the results.
    let eps_bed = permittivity.mixture_permittivity(args.alpha)?;

    // One solid phase: the bed below bed_height, gas above; q_s = rho_s chi.
    let q_s = charge_density_from_charge_per_mass(args.density, args.charge_per_mass * 1e-6);
    let mut alpha = Vec::with_capacity(grid.n_cells());
    for k in 0..grid.nz() {
        for _ in 0..grid.nx() {
            alpha.push(if grid.zc(k) < args.bed_height {
                args.alpha
            } else {
                0.0
            });
        }
    }
    let charge = vec![q_s; grid.n_cells()];
    let solve_start = Instant::now();
    let sol = model
        .solve(&[&alpha], &[&charge])
        .context("solving the Poisson equation")?;
    let solve_time = solve_start.elapsed();

    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    // The folder is this command's until its files are written.
    let _lock = orchestrator::observer::output_lock::OutputLock::acquire(&args.out)?;
    let csv_path = args.out.join("phi.csv");
    let mut csv = csv_file::create(&csv_path)?;
    csv_file::record(
        &mut csv,
        ["x_m", "z_m", "phi_V", "Ex_V_per_m", "Ez_V_per_m", "alpha"],
    )?;
    for k in 0..grid.nz() {
        for i in 0..grid.nx() {
            let p = grid.idx(i, k);
            csv_file::record(
                &mut csv,
                [
                    format!("{:.6e}", grid.xc(i)),
                    format!("{:.6e}", grid.zc(k)),
                    format!("{:.9e}", sol.phi[p]),
                    format!("{:.9e}", sol.field.ex.as_slice()[p]),
                    format!("{:.9e}", sol.field.ez.as_slice()[p]),
                    alpha[p].to_string(),
                ],
            )?;
        }
    }
    csv_file::commit(csv)?;
    let wall_path = args.out.join("wall_field.csv");
    let mut wall_csv = csv_file::create(&wall_path)?;
    csv_file::record(&mut wall_csv, ["side", "z_m", "En_V_per_m"])?;
    for f in &sol.wall.faces {
        csv_file::record(
            &mut wall_csv,
            [
                format!("{:?}", f.side),
                format!("{:.6e}", f.z),
                format!("{:.9e}", f.e_normal),
            ],
        )?;
    }
    csv_file::commit(wall_csv)?;
    let png_path = args.out.join("phi.png");
    let map = viz::Heatmap {
        title: format!("phi, glass bed chi = {} uC/kg", num(args.charge_per_mass)),
        x_label: "x [m]".into(),
        z_label: "z [m]".into(),
        value_label: "phi [V]".into(),
        x_faces: grid.x_faces().to_vec(),
        z_faces: grid.z_faces().to_vec(),
        values: sol.phi.clone(),
    };
    viz::write_heatmap_png(&png_path, &map)?;

    let d = &sol.diagnostics;
    let max_phi = sol.phi.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let max_wall = sol.wall.max_abs();
    // The 1-D slab estimate of physics.md sec. 2 with the bed's eps_m.
    let q_v = q_s * args.alpha;
    let slab_wall = args.width * q_v.abs() / (2.0 * eps_bed * VACUUM_PERMITTIVITY);
    let slab_phi = q_v.abs() * args.width.powi(2) / (8.0 * eps_bed * VACUUM_PERMITTIVITY);
    let wall_low = sol
        .wall
        .on_side(Side::West)
        .next()
        .map_or(0.0, |f| f.e_normal);
    outln!("tribobed demo: electrostatics of a charged bed of glass beads (planar slab)");
    outln!(
        "  grid {} x {} cells, {} m x {} m; bed alpha_s {} up to {} m; q_s = {:.4e} C/m^3",
        args.nx,
        args.nz,
        num(args.width),
        num(args.height),
        num(args.alpha),
        num(args.bed_height),
        q_s
    );
    outln!(
        "  permittivity {:?}: eps_m in the bed {:.4}",
        permittivity,
        eps_bed
    );
    outln!(
        "  max |phi|        = {max_phi:.4e} V   (1-D slab estimate q_v D^2/(8 eps_m eps0) = {slab_phi:.4e} V)"
    );
    outln!(
        "  max |E.n| at wall = {max_wall:.4e} V/m (slab estimate D q_v/(2 eps_m eps0) = {slab_wall:.4e} V/m; bottom west face {wall_low:.4e} V/m)"
    );
    outln!(
        "  Gauss residual   = {:.2e} (total charge {:.4e} C per m depth, boundary flux {:.4e} C)",
        d.gauss_residual,
        d.total_charge,
        d.boundary_flux
    );
    outln!("  field energy     = {:.4e} J per m depth", d.field_energy);
    outln!(
        "  solver {}: {} iterations, relative residual {:.2e}, {:.3} s",
        d.method,
        d.iterations,
        d.relative_residual,
        solve_time.as_secs_f64()
    );
    outln!(
        "  wrote {}, {}, {} ({:.2} s total)",
        csv_path.display(),
        wall_path.display(),
        png_path.display(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The demo's default solver is the electrostatics unit's.
    #[test]
    fn default_backend_is_the_units() {
        assert_eq!(
            LinearBackend::MultigridFmg.backend(),
            ElectrostaticsConfig::default().backend
        );
    }
}
