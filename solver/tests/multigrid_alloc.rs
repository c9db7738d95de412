//! Zero allocations where the CFD pays per outer iteration: updating an
//! operator's face coefficients, refreshing the multigrid hierarchy for them,
//! and the cycles of a warm-started solve. Counted with a counting global
//! allocator, per thread (the test harness's own threads allocate too).

use solver::linear::cg::Cg;
use solver::linear::multigrid::{Multigrid, MultigridConfig, SetupCounts};
use solver::linear::{LinearSolver, SolveOptions};
use solver::operators::{harmonic_face_coefficients, DiffusionOperator, ScalarBc, SideBc};
use solver::{Boundaries, Field, Geometry, Grid};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    // Const-initialised, no destructor: accessing it never allocates.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count() {
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

// SAFETY: forwards to the system allocator, only counting calls.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        System.alloc(layout)
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout)
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        System.realloc(ptr, layout, new_size)
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations_in(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.with(Cell::get);
    f();
    ALLOCATIONS.with(Cell::get) - before
}

#[test]
fn coefficient_update_and_hierarchy_refresh_allocate_nothing() {
    // The re-discretised hierarchy and the Galerkin one (GalerkinCg's), the
    // latter also on r cells stretched 1.1x (aspect ratio up to 26: every
    // level relaxed by lines, whose factors a refresh recomputes in place).
    for (config, ratio) in [
        (MultigridConfig::default(), 1.0),
        (MultigridConfig::galerkin(), 1.0),
        (MultigridConfig::galerkin(), 1.1),
    ] {
        // r-z column with the axis, a pressure-outlet-like top.
        let g = Grid::from_faces(
            Geometry::Axisymmetric,
            Grid::stretched_faces(40, 0.05, ratio).unwrap(),
            Grid::stretched_faces(167, 0.5, 1.0).unwrap(),
            Boundaries::axisymmetric_column(),
        )
        .unwrap();
        let bc = ScalarBc {
            west: SideBc::zero_gradient(),
            east: SideBc::zero_gradient(),
            south: SideBc::zero_gradient(),
            north: SideBc::zero_value(),
        };
        let coefficients = |contrast: f64| {
            let cell = Field::from_fn_cells(&g, |r, z| {
                if (r - 0.02).powi(2) + (z - 0.15).powi(2) < 0.01f64.powi(2) || z > 0.3 {
                    1.0
                } else {
                    contrast
                }
            });
            let (kx, kz) = harmonic_face_coefficients(&g, &cell).unwrap();
            (kx.into_vec(), kz.into_vec())
        };
        let (kx1, kz1) = coefficients(1e3);
        // (Standalone V-cycles diverge from contrast 1e5 on; MG-PCG does not.)
        let (kx2, kz2) = coefficients(1e4);
        let mut op = DiffusionOperator::assemble(
            &g,
            Field::from_vec(&g, solver::Location::FaceX, kx1.clone()).unwrap(),
            Field::from_vec(&g, solver::Location::FaceZ, kz1.clone()).unwrap(),
            bc,
        )
        .unwrap();
        let b: Vec<f64> = (0..op.len())
            .map(|p| ((p * 37) % 11) as f64 - 5.0)
            .collect();
        let mut x = vec![0.0; op.len()];
        let mut mg = Multigrid::new(config.clone());
        let mut pcg = Cg::with_multigrid(config.clone());
        let opts = SolveOptions::default();
        mg.solve_reduction(&op, &b, &mut x, 1e-2, &opts).unwrap();
        let mut xp = x.clone();
        pcg.solve_reduction(&op, &b, &mut xp, 1e-2, &opts).unwrap();

        // The counter sees this thread's allocations.
        assert!(allocations_in(|| drop(std::hint::black_box(vec![1u8; 10]))) >= 1);
        let n = allocations_in(|| op.set_face_coefficients(&kx2, &kz2).unwrap());
        assert_eq!(n, 0, "set_face_coefficients allocated {n} times");
        let n = allocations_in(|| mg.update(&op).unwrap());
        assert_eq!(n, 0, "hierarchy refresh allocated {n} times");
        assert_eq!(
            mg.setup_counts(),
            SetupCounts {
                builds: 1,
                refreshes: 1,
                finest_refreshes: 0
            }
        );
        // A warm-started multigrid solve: only the method name of its stats.
        let n = allocations_in(|| {
            mg.solve_reduction(&op, &b, &mut x, 1e-2, &opts).unwrap();
        });
        assert!(n <= 1, "multigrid solve allocated {n} times");
        // Back and forth, through the solve itself: still refreshes, no builds.
        op.set_face_coefficients(&kx1, &kz1).unwrap();
        let n = allocations_in(|| {
            mg.solve_reduction(&op, &b, &mut x, 1e-2, &opts).unwrap();
        });
        assert!(n <= 1, "refresh + solve allocated {n} times");
        assert_eq!(mg.setup_counts().builds, 1);
        assert_eq!(mg.setup_counts().refreshes, 2);
        // MG-PCG: the preconditioner's refresh allocates nothing either, and
        // CG keeps its work vectors from the last solve on this grid: only the
        // method name of its stats.
        let n = allocations_in(|| {
            pcg.solve_reduction(&op, &b, &mut xp, 1e-2, &opts).unwrap();
        });
        assert!(n <= 1, "refresh + MG-PCG solve allocated {n} times");
        assert_eq!(pcg.multigrid().unwrap().setup_counts().refreshes, 1);
        // Keeping the coarse levels (the CFD's later outer iterations): the
        // finest level's refresh allocates nothing either.
        pcg.reuse_coarse_levels(true);
        op.set_face_coefficients(&kx2, &kz2).unwrap();
        let n = allocations_in(|| {
            pcg.solve_reduction(&op, &b, &mut xp, 1e-2, &opts).unwrap();
        });
        assert!(n <= 1, "finest refresh + MG-PCG solve allocated {n} times");
        // (On the stretched grid the finest level is relaxed by lines, whose
        // factors only a full refresh renews: it refreshes in full instead.)
        let counts = pcg.multigrid().unwrap().setup_counts();
        if ratio == 1.0 {
            assert_eq!((counts.finest_refreshes, counts.refreshes), (1, 1));
        } else {
            assert_eq!((counts.finest_refreshes, counts.refreshes), (0, 2));
        }
    }
}
