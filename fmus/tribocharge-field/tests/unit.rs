//! The tribocharge field unit through the glue's state machine: one cell
//! against the 0-D model, the wall's own charge (conservation, its fixed
//! point), air breakdown, state save/restore and refused inputs.

use fmu_glue::{Instance, ValueRef};
use fmu_tribocharge_field::{
    default_effective_modulus, vr, TribochargeFieldUnit, DEFAULT_CHI_LIMIT, DEFAULT_DIAMETER,
};
use tribocharging::contact::HertzBracket;
use tribocharging::enhanced_flux::WallFluxLaw;
use tribocharging::wall_flux::{charging_velocity, ChargingVelocityCoefficient};
use tribocharging::zero_d::ChargingCompartment;

const RHO: f64 = materials::glass::DENSITY;
const EPS0: f64 = 8.854_187_812_8e-12;

fn get(i: &Instance<TribochargeFieldUnit>, r: ValueRef, n: usize) -> Vec<f64> {
    let mut v = vec![0.0; n];
    i.get_float64(&[r], &mut v).unwrap();
    v
}

fn scalar(i: &Instance<TribochargeFieldUnit>, r: ValueRef) -> f64 {
    get(i, r, 1)[0]
}

/// Condenser chi_eq of MGB in PMMA at sigma_wall = 0 [C/kg] (physics.md 3.3):
/// 6 eps0 dPhi / (delta_c rho d).
fn chi_eq0() -> f64 {
    6.0 * EPS0 * (-1.5) / (1e-7 * RHO * DEFAULT_DIAMETER)
}

/// A one-cell closed box lx x lz from `start` [C/kg] with a_s and Theta
/// set; constant D = 2e-5 m^2/s; flux law `law`, direct flux or Robin.
fn one_cell(
    lx: f64,
    lz: f64,
    law: u64,
    direct: bool,
    start: f64,
) -> Instance<TribochargeFieldUnit> {
    let mut i = Instance::<TribochargeFieldUnit>::new();
    i.set_uint64(&[vr::NX, vr::NZ], &[1, 1]).unwrap();
    i.set_boolean(&[vr::COLUMN], &[false]).unwrap();
    i.set_float64(&[vr::LX, vr::LZ, vr::DISPERSION], &[lx, lz, 2e-5])
        .unwrap();
    i.set_float64(&[vr::CHI_START], &[start]).unwrap();
    i.set_uint64(
        &[vr::FLUX_LAW, vr::DISPERSION_MODEL, vr::WALL_FLUX_FORM],
        &[law, 1, direct as u64],
    )
    .unwrap();
    i.enter_initialization_mode(0.0).unwrap();
    i
}

#[test]
fn one_cell_equals_the_zero_d_model_for_each_flux_law() {
    let (lx, lz, alpha, theta, dt) = (0.1, 0.2, 0.4, 5e-3, 20.0);
    let k = charging_velocity(
        ChargingVelocityCoefficient::Corrected,
        HertzBracket::Hertz16,
        RHO,
        default_effective_modulus(),
        theta,
    )
    .unwrap();
    // The grid's own wall area over volume: 2 (lx + lz) / (lx lz) per metre of depth.
    let s_over_v = 2.0 * (lx + lz) / (lx * lz);
    let mut worst: f64 = 0.0;
    for (law, code, direct) in [
        (WallFluxLaw::Plain, 0, true),
        (WallFluxLaw::Plain, 0, false),
        (WallFluxLaw::Enhanced5_14, 1, true),
        (WallFluxLaw::Reduced5_15, 2, true),
    ] {
        // A start of the opposite sign, so 5.14 crosses its kink.
        let start = if law == WallFluxLaw::Reduced5_15 {
            0.0
        } else {
            2e-5
        };
        let mut unit = one_cell(lx, lz, code, direct, start);
        unit.set_float64(&[vr::ALPHA_S], &[alpha]).unwrap();
        unit.set_float64(&[vr::THETA], &[theta]).unwrap();
        unit.exit_initialization_mode().unwrap();
        // The 0-D rate: (S/V) k for the direct flux; with the Robin face value
        // each face transfers at k_t = h k/(h + k), h = D/dn (dn = lx/2 or lz/2).
        let rate = if direct {
            s_over_v * k
        } else {
            let kt = |dn: f64| {
                let h = 2e-5 / dn;
                h * k / (h + k)
            };
            (2.0 * lz * kt(lx / 2.0) + 2.0 * lx * kt(lz / 2.0)) / (lx * lz)
        };
        let zero_d = ChargingCompartment {
            law,
            rate,
            chi_eq: chi_eq0(),
            chi_limit: DEFAULT_CHI_LIMIT,
        };
        let mut chi0 = start;
        for m in 0..60 {
            unit.do_step(m as f64 * dt, dt).unwrap();
            chi0 = zero_d.advance_backward_euler(chi0, dt);
            let chi = scalar(&unit, vr::CHI);
            let err = (chi - chi0).abs() / chi0.abs().max(1e-6);
            worst = worst.max(err);
            assert!(
                err < 1e-10,
                "{law:?} direct {direct}, step {m}: {chi} vs {chi0}"
            );
        }
        // It charged: the sign of chi_eq, a sizeable part of the way.
        assert!(chi0 < 0.0, "{law:?}: {chi0}");
    }
    eprintln!("one cell vs 0-D backward Euler: worst relative difference {worst:e}");
}

/// An 4 x 6 closed box with a wall-normal gradient in a_s and Theta, and
/// wall fields of both signs.
fn box_unit(feedback: bool, cap: bool, breakdown: f64) -> Instance<TribochargeFieldUnit> {
    let (nx, nz) = (4usize, 6usize);
    let mut i = Instance::<TribochargeFieldUnit>::new();
    i.set_uint64(&[vr::NX, vr::NZ], &[nx as u64, nz as u64])
        .unwrap();
    i.set_boolean(&[vr::COLUMN], &[false]).unwrap();
    i.set_boolean(
        &[vr::WALL_CHARGE_FEEDBACK, vr::CAP_AT_BREAKDOWN],
        &[feedback, cap],
    )
    .unwrap();
    i.set_float64(
        &[vr::LX, vr::LZ, vr::BREAKDOWN_FIELD],
        &[0.1, 0.15, breakdown],
    )
    .unwrap();
    i.enter_initialization_mode(0.0).unwrap();
    let mut alpha = vec![0.0; nx * nz];
    let mut theta = vec![0.0; nx * nz];
    for k in 0..nz {
        for c in 0..nx {
            alpha[k * nx + c] = 0.2 + 0.05 * c as f64 + 0.01 * k as f64;
            theta[k * nx + c] = 1e-3 * (1.0 + c as f64 + 0.5 * k as f64);
        }
    }
    i.set_float64(&[vr::ALPHA_S], &alpha).unwrap();
    i.set_float64(&[vr::THETA], &theta).unwrap();
    i.set_float64(&[vr::E_WALL_WEST], &[-1e5, 2e5, 4e6, 1e5, 0.0, 5e5])
        .unwrap();
    i.set_float64(&[vr::E_WALL_EAST], &[3e5; 6]).unwrap();
    i.exit_initialization_mode().unwrap();
    i
}

fn totals(i: &Instance<TribochargeFieldUnit>) -> [f64; 4] {
    [
        scalar(i, vr::Q_BULK),
        scalar(i, vr::Q_WALL_LAYER),
        scalar(i, vr::Q_WALL_SURFACE),
        scalar(i, vr::Q_TOTAL),
    ]
}

#[test]
fn bulk_wall_layer_and_wall_charge_are_conserved_on_a_grid() {
    for feedback in [false, true] {
        let mut i = box_unit(feedback, false, 3e6);
        let mut gained: f64 = 0.0;
        for m in 0..40 {
            i.do_step(m as f64 * 30.0, 30.0).unwrap();
            let [bulk, layer, wall, total] = totals(&i);
            gained = gained.max((bulk + layer).abs());
            assert_eq!(total, bulk + layer + wall);
            // The particles' charge came off the wall: the sum stays at zero.
            assert!(
                total.abs() <= 1e-12 * gained,
                "feedback {feedback}, step {m}: total {total:e}, particle charge {:e}",
                bulk + layer
            );
            assert!(scalar(&i, vr::CHARGE_BALANCE_ERROR).abs() <= 1e-12 * gained);
        }
        // Charging happened: negative particles, positive wall, and a gradient
        // toward the walls (the wall layer charged more per mass than the bulk).
        let [bulk, layer, wall, _] = totals(&i);
        assert!(
            bulk < 0.0 && layer < 0.0 && wall > 0.0,
            "{bulk} {layer} {wall}"
        );
        let (cb, cw) = (scalar(&i, vr::CHI_BULK), scalar(&i, vr::CHI_WALL_LAYER));
        assert!(cw < cb && cb < 0.0, "chi bulk {cb}, wall layer {cw}");
        eprintln!(
            "feedback {feedback}: particle charge {:e} C, |total|/particle {:e}",
            bulk + layer,
            (bulk + layer + wall).abs() / (bulk + layer).abs()
        );
    }
}

#[test]
fn the_wall_charge_moves_chi_eq_to_the_conserving_fixed_point() {
    // One cell with the wall's own charge on: the particles take what the wall
    // gives, sigma = -M V chi / A, and chi_eq(sigma) = chi_eq0 + 3 sigma/(rho d)
    // (condenser, physics.md 3.2-3.3), so the steady state is
    // chi = chi_eq0 / (1 + 3 M V / (rho d A)).
    let (lx, lz, alpha, theta) = (0.02, 0.02, 0.3, 1e-2);
    let mut i = Instance::<TribochargeFieldUnit>::new();
    i.set_uint64(&[vr::NX, vr::NZ], &[1, 1]).unwrap();
    i.set_boolean(&[vr::COLUMN], &[false]).unwrap();
    i.set_boolean(&[vr::WALL_CHARGE_FEEDBACK], &[true]).unwrap();
    i.set_float64(&[vr::LX, vr::LZ], &[lx, lz]).unwrap();
    i.set_uint64(&[vr::DISPERSION_MODEL, vr::WALL_FLUX_FORM], &[1, 1])
        .unwrap();
    i.enter_initialization_mode(0.0).unwrap();
    i.set_float64(&[vr::ALPHA_S], &[alpha]).unwrap();
    i.set_float64(&[vr::THETA], &[theta]).unwrap();
    i.exit_initialization_mode().unwrap();
    for m in 0..400 {
        i.do_step(m as f64 * 1e4, 1e4).unwrap();
    }
    let m_v = alpha * RHO * lx * lz;
    let area = 2.0 * (lx + lz);
    let expected = chi_eq0() / (1.0 + 3.0 * m_v / (RHO * DEFAULT_DIAMETER * area));
    let chi = scalar(&i, vr::CHI);
    assert!(
        ((chi - expected) / expected).abs() < 1e-9,
        "{chi} vs {expected}"
    );
    // Far below the uncharged-wall chi_eq: the wall charge matters here.
    assert!(expected.abs() < 0.5 * chi_eq0().abs());
    let sigma = get(&i, vr::SIGMA_WALL_WEST, 1)[0];
    assert!((sigma - (-m_v * chi / area)).abs() < 1e-9 * sigma.abs());
}

#[test]
fn breakdown_is_reported_where_and_when_and_capping_stops_the_charging_there() {
    // West face k = 2 sees 4 MV/m >= 3 MV/m from the first step.
    for cap in [false, true] {
        let mut i = box_unit(false, cap, 3e6);
        assert_eq!(scalar(&i, vr::BREAKDOWN_TIME), -1.0);
        i.do_step(0.0, 10.0).unwrap();
        i.do_step(10.0, 10.0).unwrap();
        let mut n = [0u64];
        i.get_uint64(&[vr::BREAKDOWN_FACES], &mut n).unwrap();
        assert_eq!(n[0], 1);
        assert_eq!(scalar(&i, vr::BREAKDOWN_TIME), 0.0);
        assert_eq!(scalar(&i, vr::E_WALL_MAX), 4e6);
        assert_eq!(scalar(&i, vr::BREAKDOWN_X), 0.0);
        assert!((scalar(&i, vr::BREAKDOWN_Z) - 2.5 * 0.15 / 6.0).abs() < 1e-15);
        let j = get(&i, vr::J_WALL_WEST, 6);
        if cap {
            assert_eq!(j[2], 0.0, "{j:?}");
        } else {
            assert!(j[2] < 0.0, "{j:?}");
        }
        assert!(j[1] < 0.0 && j[3] < 0.0, "{j:?}");
    }
}

#[test]
fn a_restored_state_continues_bit_for_bit() {
    let mut i = box_unit(true, true, 3e6);
    for m in 0..3 {
        i.do_step(m as f64 * 10.0, 10.0).unwrap();
    }
    let saved = i.save_unit_state().unwrap();
    let run = |i: &mut Instance<TribochargeFieldUnit>| {
        for m in 3..6 {
            i.do_step(m as f64 * 10.0, 10.0).unwrap();
        }
        let mut v = get(i, vr::CHI, 24);
        v.extend(get(i, vr::SIGMA_WALL_EAST, 6));
        v.extend(totals(i));
        v
    };
    let first = run(&mut i);
    i.restore_unit_state(&saved).unwrap();
    let second = run(&mut i);
    assert!(first
        .iter()
        .zip(&second)
        .all(|(a, b)| a.to_bits() == b.to_bits()));
    assert!(matches!(
        i.restore_unit_state(b"garbage"),
        Err(e) if e.to_string().contains("invalid state: truncated state")
    ));
    // A state of another grid is refused.
    let mut other = Instance::<TribochargeFieldUnit>::new();
    other.enter_initialization_mode(0.0).unwrap();
    other.exit_initialization_mode().unwrap();
    assert!(matches!(
        other.restore_unit_state(&saved),
        Err(e) if e.to_string().contains("invalid state: state is for (nx, nz, n_phases)")
    ));
}

#[test]
fn bad_parameters_are_refused_naming_the_key() {
    let mut i = Instance::<TribochargeFieldUnit>::new();
    for (r, v, key) in [
        (vr::FLUX_LAW, 3, "flux_law"),
        (vr::BRACKET, 20, "bracket"),
        (vr::DISPERSION_MODEL, 2, "dispersion_model"),
        (vr::NX, 0, "nx"),
    ] {
        let e = i.set_uint64(&[r], &[v]).unwrap_err();
        assert!(e.contains(key), "{e}");
    }
    for (r, v, key) in [
        (vr::BREAKDOWN_FIELD, -1.0, "breakdown_field"),
        (vr::EFFECTIVE_MODULUS, 0.0, "effective_modulus"),
        (vr::DENSITY, -2.0, "density"),
        (vr::RESTITUTION, 1.5, "restitution"),
    ] {
        let e = i.set_float64(&[r], &[v]).unwrap_err();
        assert!(e.contains(key), "{e}");
    }
    // 5.15 with |chi_limit| > |chi_eq|: refused when the model is built
    // (exitInitializationMode; arrays may be set in initialization mode).
    i.set_uint64(&[vr::FLUX_LAW], &[2]).unwrap();
    i.enter_initialization_mode(0.0).unwrap();
    i.set_float64(&[vr::CHI_LIMIT], &[-1.0]).unwrap();
    let e = i.exit_initialization_mode().unwrap_err();
    assert!(e.contains("5.15"), "{e}");
    i.set_float64(&[vr::CHI_LIMIT], &[-1e-5]).unwrap();
    // Inputs out of range are refused; the instance stays usable.
    assert!(matches!(
        i.set_float64(&[vr::ALPHA_S], &[1.5; 128]),
        Err(e) if e.to_string().contains("invalid value for 'alpha_s'")
    ));
    assert!(matches!(
        i.set_float64(&[vr::THETA], &[-1.0; 128]),
        Err(e) if e.to_string().contains("invalid value for 'theta'")
    ));
    i.exit_initialization_mode().unwrap();
    assert!(i.do_step(0.0, 1.0).is_ok());
}

#[test]
fn the_variable_table_gives_a_model_description() {
    // Every unit string parses and every array is bound to the structural parameters.
    let info = fmu_glue::CoSimUnit::info(&TribochargeFieldUnit::default());
    let xml = fmu_glue::model_description_xml(&info, "tribocharge_field").unwrap();
    assert!(xml.contains("modelIdentifier=\"tribocharge_field\""));
    assert!(xml.contains("name=\"j_wall_west\""));
}

#[test]
fn an_axisymmetric_column_with_two_phases_conserves_charge() {
    // r-z: the axis (west) takes no charge, the side wall (east) does; the
    // inlet and outlet are closed to charge; two phases share the wall charge.
    let (nx, nz, np) = (5usize, 8usize, 2usize);
    let n = nx * nz;
    let mut i = Instance::<TribochargeFieldUnit>::new();
    i.set_uint64(
        &[vr::NX, vr::NZ, vr::N_PHASES],
        &[nx as u64, nz as u64, np as u64],
    )
    .unwrap();
    i.set_boolean(&[vr::AXISYMMETRIC, vr::WALL_CHARGE_FEEDBACK], &[true, true])
        .unwrap();
    i.set_float64(&[vr::LX, vr::LZ], &[0.05, 0.2]).unwrap();
    i.enter_initialization_mode(0.0).unwrap();
    i.set_float64(&[vr::DIAMETER], &[267e-6, 120e-6]).unwrap();
    let alpha: Vec<f64> = (0..n * np).map(|c| 0.1 + 0.01 * (c % nx) as f64).collect();
    let theta: Vec<f64> = (0..n * np).map(|c| 2e-3 + 1e-3 * (c % 3) as f64).collect();
    i.set_float64(&[vr::ALPHA_S], &alpha).unwrap();
    i.set_float64(&[vr::THETA], &theta).unwrap();
    i.exit_initialization_mode().unwrap();
    for m in 0..30 {
        i.do_step(m as f64 * 20.0, 20.0).unwrap();
    }
    let [bulk, layer, wall, total] = totals(&i);
    assert!(
        bulk < 0.0 && layer < 0.0 && wall > 0.0,
        "{bulk} {layer} {wall}"
    );
    assert!(total.abs() <= 1e-13 * (bulk + layer).abs(), "{total:e}");
    assert_eq!(get(&i, vr::SIGMA_WALL_WEST, nz), vec![0.0; nz]);
    assert!(get(&i, vr::SIGMA_WALL_EAST, nz).iter().all(|s| *s > 0.0));
    // The finer phase charges more per mass (chi_eq ~ 1/d_p).
    let chi = get(&i, vr::CHI_WALL_LAYER, 2);
    assert!(chi[1] < chi[0] && chi[0] < 0.0, "{chi:?}");
}
