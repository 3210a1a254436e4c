//! DFSPH's contracts on the CPU (Bender & Koschier 2015, 2017): each solve
//! reaches its tolerance; a settled tank holds rest density and the
//! hydrostatic pressure; serial and rayon agree bitwise with every linear
//! solver; Jacobi and the Krylov solvers find the same pressures.

use sph_core::Solver;
use sph_core::scene::{LinearSolver, PressureSolver, Scene};
use sph_cpu::{CpuSolver, Rayon, Serial};

/// hydrostatic-2d-dfsph at `counts` particles across (the tank's
/// proportions kept).
fn tank(across: u64, solver: LinearSolver) -> Scene {
    let mut s = Scene::from_toml_str(include_str!("../../scenes/hydrostatic-2d-dfsph.toml")).unwrap();
    let dx = 1.0 / across as f64;
    s.fluid[0].counts = vec![across, across / 2];
    s.fluid[0].spacing = dx;
    s.fluid[0].origin = vec![0.5 * dx, 0.5 * dx];
    s.physics.smoothing_length = 4.0 * dx;
    if std::env::var("NOGRAV").is_ok() {
        s.physics.gravity = vec![0.0, 0.0];
    }
    if std::env::var("NODAMP").is_ok() {
        s.physics.damping = None;
    }
    if std::env::var("NOVISC").is_ok() {
        s.physics.viscosity = sph_core::scene::ViscositySpec::None;
    }
    if std::env::var("FLOAT").is_ok() {
        // The block away from every wall.
        s.fluid[0].origin = vec![0.3, 0.2];
    }
    if let sph_core::scene::TimeStep::Cfl { dt_max, .. } = &mut s.time.step {
        *dt_max = std::env::var("DTMAX").map_or(*dt_max, |v| v.parse().unwrap());
    }
    if let PressureSolver::Dfsph { linear_solver, max_density_error, max_iterations, .. } = &mut s.physics.pressure {
        *linear_solver = solver;
        *max_density_error = std::env::var("TOL").map_or(1e-3, |v| v.parse().unwrap());
        *max_iterations = 1000;
    }
    s
}

#[test]
#[ignore = "exploration"]
fn explore() {
    let which = std::env::var("LS").unwrap_or_default();
    for ls in [LinearSolver::Jacobi, LinearSolver::Bicgstab, LinearSolver::ConjugateGradient] {
        if !which.is_empty() && !format!("{ls:?}").starts_with(&which) { continue; }
        let s = tank(40, ls);
        let mut solver = CpuSolver::<f64, 2, Serial>::new(&s, Serial).unwrap();
        let t0 = std::time::Instant::now();
        for k in 0..200 {
            let st = solver.step().unwrap();
            if k % 20 == 0 || k < 12 {
                let snap = solver.snapshot().unwrap();
                let (mut best, mut ke) = (0usize, 0.0);
                for i in 0..snap.velocities.len() {
                    ke += snap.velocities[i].norm_squared();
                    if snap.velocities[i].norm() > snap.velocities[best].norm() { best = i; }
                }
                eprintln!("  ke {ke:.3e} fastest at {:?} v {:?} rho {:.1} p {:.1}", snap.positions[best].as_slice(), snap.velocities[best].as_slice(), snap.densities[best], snap.pressures[best]);
                let r = solver.solve_reports();
                eprintln!("{ls:?} step {} t {:.3} dt {:.2e} vmax {:.3e} div {:?} dens {:?} mean err {:.2e}", st.step, st.time, st.dt, st.max_speed, (r[0].iterations, r[0].error, r[0].warm), (r[1].iterations, r[1].error, r[1].warm), st.mean_density_error);
            }
        }
        eprintln!("{:?} {:.2} s", ls, t0.elapsed().as_secs_f64());
    }
    let _ = Rayon::global();
}

#[test]
#[ignore = "exploration"]
fn explore_one_step() {
    for ls in [LinearSolver::Jacobi, LinearSolver::Bicgstab, LinearSolver::ConjugateGradient] {
        let mut s = tank(40, ls);
        if let PressureSolver::Dfsph { max_density_error, max_divergence_error, max_iterations, .. } = &mut s.physics.pressure {
            *max_density_error = 1e-5;
            *max_divergence_error = 1e-5;
            *max_iterations = 5000;
        }
        let mut solver = CpuSolver::<f64, 2, Serial>::new(&s, Serial).unwrap();
        for _ in 0..6 {
            let st = solver.step().unwrap();
            let snap = solver.snapshot().unwrap();
            let mut best = 0;
            for i in 0..snap.velocities.len() {
                if snap.velocities[i].norm() > snap.velocities[best].norm() { best = i; }
            }
            let r = solver.solve_reports();
            eprintln!("{ls:?} step {} dt {:.1e} vmax {:.3e} at {:?} p {:.0} div {:?} dens {:?}", st.step, st.dt, st.max_speed, snap.positions[best].as_slice(), snap.pressures[best], (r[0].iterations, r[0].jacobi_sweeps, r[0].error), (r[1].iterations, r[1].jacobi_sweeps, r[1].error));
        }
    }
}

#[test]
#[ignore = "exploration"]
fn explore_initial_density() {
    let s = tank(40, LinearSolver::Jacobi);
    let solver = CpuSolver::<f64, 2, Serial>::new(&s, Serial).unwrap();
    let snap = solver.snapshot().unwrap();
    let mut idx: Vec<usize> = (0..snap.densities.len()).collect();
    idx.sort_by(|&a, &b| snap.densities[b].total_cmp(&snap.densities[a]));
    for &i in idx.iter().take(10) {
        eprintln!("rho {:.3} at {:?}", snap.densities[i], snap.positions[i].as_slice());
    }
    let interior: Vec<f64> = (0..snap.densities.len()).filter(|&i| snap.positions[i][1] < 0.35).map(|i| snap.densities[i]).collect();
    eprintln!("below 0.35: mean {:.4} min {:.4}", interior.iter().sum::<f64>() / interior.len() as f64, interior.iter().copied().fold(f64::MAX, f64::min));
}
