//! Contract: `Solver::stats()` is cheap (no readback from the GPU, no pass
//! over the particles on the CPU per call): its count of particles inside
//! the solid is taken as the step moves them, and agrees with the
//! snapshot's on every backend. Checked on dam-break-2d (at half its
//! resolution: 800 particles) without walls, whose column falls through
//! the floor: at each of four times the count
//! equals the particles with phi < 0 in the snapshot (in f32, to within
//! the particles within rounding of the wall, which it may put on either
//! side).

use super::backends;
use super::hard_cases::at_half_resolution;
use sph::core::geometry::Sdf;
use sph::core::scene::BoundaryModel;

#[test]
fn the_count_outside_follows_the_particles_on_every_backend() {
    let mut scene = at_half_resolution("dam-break-2d");
    scene.boundary.model = BoundaryModel::None;
    scene.boundary.guard = None;
    let sdf = scene.boundary.geometry.build::<f64, 2>().unwrap();
    for subject in backends::all() {
        let mut solver = subject.builder.build::<2>(&scene).unwrap();
        assert_eq!(solver.stats().particles_outside, 0);
        let mut fell = 0;
        for k in 1..=4 {
            let stats = solver.advance_to(0.05 * f64::from(k)).unwrap();
            let s = solver.snapshot().unwrap();
            let tol = |x: &nalgebra::Vector2<f64>| subject.position_tolerance(x.as_slice());
            let below = s
                .positions
                .iter()
                .filter(|x| sdf.distance(x) < -tol(x))
                .count() as u64;
            let near = s
                .positions
                .iter()
                .filter(|x| sdf.distance(x) < tol(x))
                .count() as u64;
            eprintln!(
                "{} t = {:.2}: {} outside ({below} to {near} in the snapshot)",
                subject.label, s.time, stats.particles_outside
            );
            assert!(
                (below..=near).contains(&stats.particles_outside),
                "{}: {} outside, snapshot {below}..{near}",
                subject.label,
                stats.particles_outside
            );
            assert_eq!(solver.stats(), stats, "stats() is the step's");
            fell = stats.particles_outside;
        }
        assert!(
            fell > 100,
            "{}: the column did not fall: {fell}",
            subject.label
        );
    }
}
