//! The work each CPU stage does per run: the bytes it must move and the
//! floating-point operations it computes, counted from its source for
//! the options the model runs (issue 18: each stage's throughput read
//! against the machine's measured bandwidth and arithmetic peak).
//!
//! **Bytes** are the compulsory traffic: every particle array the stage
//! reads or writes counted once (`D` reals a vector, one a scalar, four
//! bytes an index), the neighbour lists once (four bytes a pair and an
//! offset a particle) and DFSPH's per-pair gradient cache once. The
//! neighbours' values a pair loop gathers are not counted: the particles
//! are kept in Z-order, so those hit cache. It is the least the stage can
//! move; a stage that takes `k` times `bytes / bandwidth` is `k` times
//! off the bandwidth limit.
//!
//! **Flops** are the operations as written in the stage's loops: each `+
//! - * /`, square root and library function one, comparisons and
//! selections none, the kernels' own counts from
//! [`KernelKind::flops`](sph_core::kernels::KernelKind::flops). A pair's
//! distance is `3 D` (`D` differences, `D` squares summed, one root).
//!
//! Not counted: the guard's and the walls' signed-distance evaluations
//! (their cost depends on the geometry's tree), the Z-order keys and
//! the hash (integer work), and the rayon scheduling. The Krylov solves'
//! vector work inside faer is estimated from the algorithms, not counted
//! ([`dfsph::krylov_solve`]). The relaxation test scheme has no model; its
//! rows read `-`.

use super::Work;
use crate::cpu_solver::CpuSolver;
use crate::executor::Executor;
use sph_boundaries::WallSample;
use sph_core::Real;
use sph_core::model::Viscosity;

/// The sizes a model counts with.
struct Sizes {
    /// Particles.
    n: f64,
    /// Ordered pairs in the neighbour lists, each particle with itself.
    pairs: f64,
    /// Dimension.
    d: f64,
    /// Bytes of a real.
    s: f64,
}

impl Sizes {
    fn of<T: Real, const D: usize, X: Executor>(s: &CpuSolver<T, D, X>) -> Self {
        Self {
            n: s.x.len() as f64,
            pairs: s.neighbours.pairs() as f64,
            d: D as f64,
            s: size_of::<T>() as f64,
        }
    }

    /// A vector's bytes.
    fn v(&self) -> f64 {
        self.d * self.s
    }

    /// A pair's distance: differences, squares summed, root.
    fn distance(&self) -> f64 {
        3.0 * self.d
    }

    /// Walking the lists: an index a pair, an offset a particle.
    fn lists(&self) -> f64 {
        4.0 * self.pairs + 4.0 * self.n
    }

    /// `per_particle` bytes and flops for each particle.
    fn particles(&self, bytes: f64, flops: f64) -> Work {
        Work {
            bytes: self.n * bytes,
            flops: self.n * flops,
        }
    }

    /// DFSPH's per-pair gradient cache (`D` reals a pair) read or written
    /// once.
    fn cache(&self) -> Work {
        Work {
            bytes: self.pairs * self.v(),
            flops: 0.0,
        }
    }

    /// A pass over the pairs (the lists walked) with `flops` a pair.
    fn pair_pass(&self, flops: f64) -> Work {
        Work {
            bytes: self.lists(),
            flops: self.pairs * flops,
        }
    }
}

/// The Z-order reorder, where it ran this step: each permuted array read
/// and written (positions, velocities, masses, densities, pressures, ids,
/// the carried fields), the keys and the permutation.
pub(crate) fn reorder<T: Real, const D: usize, X: Executor>(s: &CpuSolver<T, D, X>) -> Work {
    if !s.stats.step.is_multiple_of(s.model.reorder_every) {
        return Work::default();
    }
    let z = Sizes::of(s);
    let carried = s.carried.len() as f64 / z.n.max(1.0);
    let arrays = 2.0 * z.v() + (3.0 + carried) * z.s + 4.0;
    z.particles(2.0 * arrays + 8.0 + 4.0, 0.0)
}

/// The grid and the neighbour lists: cells from the positions (`D`
/// products and floors), the counting sort over the hash table, every
/// candidate's distance against the support (written, kept or not: the
/// branch-free filter), the lists written; and the wall samples. Where
/// the search sums the density, its pairs too.
pub(crate) fn neighbours<T: Real, const D: usize, X: Executor>(s: &CpuSolver<T, D, X>) -> Work {
    let z = Sizes::of(s);
    let candidates = s.neighbours.candidates() as f64;
    let buckets = s.grid.buckets() as f64;
    // Cells (D i64) and buckets written, read back by the sort and the
    // build; the table's starts written and read thrice; the sorted
    // indices written.
    let cells = z.v() + (8.0 * z.d + 4.0) * 2.0 + 4.0 * 2.0;
    let sort = 3.0 * 4.0 * buckets;
    let walls = if s.model.walls.has_forces() {
        z.v() + size_of::<Option<WallSample<T, D>>>() as f64
    } else {
        0.0
    };
    let search = Work {
        bytes: z.n * (cells + walls) + sort + 4.0 * candidates + 4.0 * z.n,
        flops: z.n * 2.0 * z.d + candidates * (3.0 * z.d - 1.0),
    };
    if s.neighbours.has_sums() {
        // The summed density's pairs, on the filter's squared distances:
        // root, kernel, product and sum; the sums written.
        let w = s.model.density.kernel.kind().flops().w;
        search
            + Work {
                bytes: z.n * z.s,
                flops: z.pairs * (w + 3.0),
            }
    } else {
        search
    }
}

/// The summed density (each pair `m_j W`, its distance and root) and the
/// equation of state, or only the walls' share and the equation of state
/// where the search summed the pairs; or, with the continuity equation,
/// the carried densities and pressures copied.
pub(crate) fn density<T: Real, const D: usize, X: Executor>(s: &CpuSolver<T, D, X>) -> Work {
    let z = Sizes::of(s);
    if s.model.density.continuity.is_some() {
        return z.particles(4.0 * z.s, 0.0);
    }
    let w = s.model.density.kernel.kind().flops().w;
    let eos = if s.model.pressure.eos.is_some() {
        3.0
    } else {
        0.0
    };
    if s.neighbours.has_sums() {
        // The search's sums read, the walls' share added.
        return z.particles(4.0 * z.s, 1.0 + eos);
    }
    z.pair_pass(z.distance() + w + 2.0) + z.particles(z.v() + 3.0 * z.s, eos)
}

/// The density check: every density read.
pub(crate) fn check_density<T: Real, const D: usize, X: Executor>(s: &CpuSolver<T, D, X>) -> Work {
    let z = Sizes::of(s);
    z.particles(z.s, 0.0)
}

/// The viscosity pair term's operations beyond the pair's distance and
/// gradient factor.
fn viscosity_pair<T: Real, const D: usize>(visc: &Viscosity<T, D>, d: f64) -> f64 {
    match visc {
        // (v_j - v_i) V_j lap W, summed.
        Viscosity::Mueller { kernel, .. } => 3.0 * d + 1.0 + kernel.kind().flops().laplacian,
        // m_j (rho_i + rho_j) / (rho_i rho_j) r^2 gf / (r^2 + eta^2) and
        // eta^2, times (v_i - v_j), summed.
        Viscosity::Morris { .. } => 3.0 * d + 10.0,
        // v_ij . r (min), rho_bar, the one division, mu and Pi, and the
        // vector product, summed.
        Viscosity::Monaghan { .. } => 5.0 * d + 13.0,
    }
}

/// WCSPH's forces: each particle's `p / rho^2` and `m / rho`; each pair's
/// distance, the pressure kernel's gradient factor, the pressure term
/// (symmetric `r (m_j (p_i/rho_i^2 + p_j/rho_j^2) gf)` or seed `r ((p_i +
/// p_j) V_j gf)`), the viscosity term, and the diffusion's stiffness
/// where the CFL step takes it.
pub(crate) fn forces<T: Real, const D: usize, X: Executor>(s: &CpuSolver<T, D, X>) -> Work {
    let z = Sizes::of(s);
    let m = &s.model;
    let grad = m.pressure.kernel.kind().flops().grad;
    // Either form: a sum and two products, `D` products, `D` sums.
    let pressure = 2.0 * z.d + 3.0;
    let viscosity = m.viscosity.as_ref().map_or(0.0, |v| viscosity_pair(v, z.d));
    let stiffness = if crate::scheme::wcsph::diffusion_stiffness(m).is_some() {
        2.0
    } else {
        0.0
    };
    let per_pair = z.distance() + grad + pressure + viscosity + stiffness;
    // Read: x, v, m, rho, p; written: p / rho^2, m / rho, a, stiffness.
    let own = 2.0 * z.v() + 3.0 * z.s + 2.0 * z.s + z.v() + z.s;
    z.pair_pass(per_pair) + z.particles(own, 4.0 + 3.0 * z.d)
}

/// The time step: the largest speed and acceleration (velocities and
/// accelerations read, their squares).
pub(crate) fn time_step<T: Real, const D: usize, X: Executor>(s: &CpuSolver<T, D, X>) -> Work {
    let z = Sizes::of(s);
    z.particles(2.0 * z.v(), 2.0 * (2.0 * z.d - 1.0))
}

/// Symplectic Euler's kick, `v + a dt` (and the damping's scale).
pub(crate) fn kick<T: Real, const D: usize, X: Executor>(s: &CpuSolver<T, D, X>) -> Work {
    let z = Sizes::of(s);
    z.particles(3.0 * z.v(), 3.0 * z.d)
}

/// The continuity equation: each pair's flux `m_j (v_i - v_j) . r gf`
/// and delta-SPH diffusion (the hydrostatic excess and its `V_j r^2 gf /
/// (r^2 + eta^2)`); each particle's hydrostatic factor and update.
pub(crate) fn continuity<T: Real, const D: usize, X: Executor>(s: &CpuSolver<T, D, X>) -> Work {
    let z = Sizes::of(s);
    let grad = s.model.density.kernel.kind().flops().grad;
    let per_pair = z.distance() + grad + (3.0 * z.d + 2.0) + (2.0 * z.d + 3.0) + 8.0;
    // Read: x, v, m, rho, q; written q and the new density.
    z.pair_pass(per_pair) + z.particles(2.0 * z.v() + 5.0 * z.s, 6.0)
}

/// Particle shifting's shifts (Lind et al. 2012): each pair's distance,
/// `W` (with the tensile weight) and gradient, and its shares of the
/// concentration, velocity (an outer product) and density gradients;
/// each particle's limited shift and its velocity and density
/// corrections, and the largest speed.
pub(crate) fn shifts<T: Real, const D: usize, X: Executor>(s: &CpuSolver<T, D, X>) -> Work {
    let z = Sizes::of(s);
    let k = s.model.density.kernel.kind().flops();
    let (d, d2) = (z.d, z.d * z.d);
    let per_pair = z.distance()
        + d
        + k.grad
        + k.w
        + 4.0
        + (1.0 + 2.0 * d)
        + (2.0 * d + 2.0 * d2)
        + (2.0 + 2.0 * d);
    // Read: x, v, rho, volume, and v again for the largest speed; written:
    // dr, dv, drho.
    let own = 3.0 * z.v() + 2.0 * z.s + 2.0 * z.v() + z.s;
    z.pair_pass(per_pair) + z.particles(own, 2.0 * d2 + 6.0 * d + 4.0)
}

/// The shift's corrections carried into the step's velocities (and, with
/// the continuity equation, densities).
pub(crate) fn shift_corrections<T: Real, const D: usize, X: Executor>(
    s: &CpuSolver<T, D, X>,
) -> Work {
    let z = Sizes::of(s);
    let density = if s.model.density.continuity.is_some() {
        z.particles(3.0 * z.s, 1.0)
    } else {
        Work::default()
    };
    z.particles(3.0 * z.v(), z.d) + density
}

/// WCSPH's shifting stage: the shifts and their corrections.
pub(crate) fn shifting<T: Real, const D: usize, X: Executor>(s: &CpuSolver<T, D, X>) -> Work {
    shifts(s) + shift_corrections(s)
}

/// The drift: `x + v dt` (and the shift), wrapped; the speed's square for
/// the checks (positions and velocities read and written).
pub(crate) fn drift<T: Real, const D: usize, X: Executor>(s: &CpuSolver<T, D, X>) -> Work {
    let z = Sizes::of(s);
    z.particles(4.0 * z.v(), 2.0 * z.d + 2.0 * z.d - 1.0)
}

/// The commit: buffers swapped, and with the continuity equation every
/// pressure from its new density by the equation of state.
pub(crate) fn commit<T: Real, const D: usize, X: Executor>(s: &CpuSolver<T, D, X>) -> Work {
    let z = Sizes::of(s);
    if s.model.density.continuity.is_some() && s.model.pressure.eos.is_some() {
        z.particles(2.0 * z.s, 3.0)
    } else {
        Work::default()
    }
}

/// DFSPH's products with the pressure operator over the gradient cache
/// (`dfsph/operator.rs`): each pair's cached `m_j grad W_ij` read (and
/// its index), one gather and `D` products and sums.
pub(crate) mod dfsph {
    use super::{Sizes, Work};
    use crate::cpu_solver::CpuSolver;
    use crate::executor::Executor;
    use sph_core::Real;

    /// `-(G kappa)_i = -(kappa_i S_i + sum_j kappa_j m_j grad W_ij)`.
    fn accelerations(z: &Sizes) -> Work {
        z.cache() + z.pair_pass(2.0 * z.d) + z.particles(2.0 * z.v() + z.s, 2.0 * z.d)
    }

    /// `(D u)_i = u_i . S_i - sum_j u_j . m_j grad W_ij`, and with a source
    /// `b_i + scale (D u)_i`.
    fn divergence(z: &Sizes, affine: bool) -> Work {
        let (scalars, flops) = if affine { (2.0, 2.0) } else { (1.0, 0.0) };
        z.cache()
            + z.pair_pass(2.0 * z.d)
            + z.particles(2.0 * z.v() + scalars * z.s, 2.0 * z.d + flops)
    }

    /// `ap = -G kappa`, `r = b + dt^2 D ap`.
    fn apply(z: &Sizes) -> Work {
        accelerations(z) + divergence(z, true)
    }

    /// The solve's error: `|min(A_ii kappa_i, -r_i)|` summed (`r`,
    /// `kappa`, the diagonal read).
    fn error(z: &Sizes) -> Work {
        z.particles(3.0 * z.s, 3.0)
    }

    /// A solve's start: the cold error, the warm stiffnesses and (where
    /// there are carried stiffnesses, as the start tests) their apply and
    /// error, and the start's stiffnesses copied as the solve's best.
    fn start<T: Real, const D: usize, X: Executor>(s: &CpuSolver<T, D, X>, z: &Sizes) -> Work {
        let warm = if crate::scheme::dfsph::has_carried(s, s.dfsph.solve) {
            apply(z) + error(z)
        } else {
            Work::default()
        };
        z.particles(6.0 * z.s, 2.0) + warm
    }

    /// The pass before the solves: each pair's distance, `W` and gradient
    /// factor, `m_j W` summed, `m_j gf r` cached (written) and summed,
    /// `|m_j grad W|^2 / m_j` summed; each particle's density, total
    /// gradient and diagonal written.
    pub(crate) fn density_and_factors<T: Real, const D: usize, X: Executor>(
        s: &CpuSolver<T, D, X>,
    ) -> Work {
        let z = Sizes::of(s);
        let k = s.model.density.kernel.kind().flops();
        let per_pair = z.distance() + k.w + k.grad + 2.0 + (1.0 + z.d) + z.d + (2.0 * z.d + 1.0);
        z.cache() + z.pair_pass(per_pair) + z.particles(2.0 * z.v() + 3.0 * z.s, 2.0 * z.d + 1.0)
    }

    /// The non-pressure forces: each particle's volume, the viscosity's
    /// pairs (distance, the pressure kernel's factor for Morris's term),
    /// gravity.
    pub(crate) fn non_pressure_forces<T: Real, const D: usize, X: Executor>(
        s: &CpuSolver<T, D, X>,
    ) -> Work {
        let z = Sizes::of(s);
        let own = z.particles(2.0 * z.v() + 3.0 * z.s + z.v(), 1.0 + 2.0 * z.d);
        match &s.model.viscosity {
            Some(v) => {
                let grad = s.model.pressure.kernel.kind().flops().grad;
                own + z.pair_pass(z.distance() + grad + super::viscosity_pair(v, z.d))
            }
            None => own,
        }
    }

    /// The relaxation's power iterations (as many as it took: 20 in the
    /// first step, one after): an apply each, the scaled residual, two
    /// norms and the carried vector's update.
    pub(crate) fn relaxation<T: Real, const D: usize, X: Executor>(s: &CpuSolver<T, D, X>) -> Work {
        let z = Sizes::of(s);
        let runs = f64::from(s.dfsph.power_iterations);
        (apply(&z) + z.particles(8.0 * z.s, 6.0)) * runs
    }

    /// A source (`D` of the velocities, scaled and shifted per particle)
    /// and its solve's start.
    pub(crate) fn source<T: Real, const D: usize, X: Executor>(s: &CpuSolver<T, D, X>) -> Work {
        let z = Sizes::of(s);
        divergence(&z, false) + z.particles(2.0 * z.s, 3.0) + start(s, &z)
    }

    /// The Chebyshev-accelerated projected sweep: the diagonal, residual,
    /// iterate and the one before read, both written.
    pub(crate) fn update<T: Real, const D: usize, X: Executor>(s: &CpuSolver<T, D, X>) -> Work {
        let z = Sizes::of(s);
        z.particles(6.0 * z.s, 7.0)
    }

    /// An iteration's apply and its error; the iterate copied where it
    /// was the best, or the best copied back, applied and its error taken
    /// where the guard restarted (`dfsph::guard`).
    pub(crate) fn apply_stage<T: Real, const D: usize, X: Executor>(
        s: &CpuSolver<T, D, X>,
    ) -> Work {
        let z = Sizes::of(s);
        let once = apply(&z) + error(&z);
        if s.dfsph.restarted {
            once + apply(&z) + error(&z) + z.particles(3.0 * z.s, 0.0)
        } else if s.dfsph.kept {
            once + z.particles(2.0 * z.s, 0.0)
        } else {
            once
        }
    }

    /// A solve's finish: the best iterate copied back and applied where it
    /// was restored, the stiffnesses carried (scaled), the velocities
    /// corrected by `dt ap`.
    fn finish<T: Real, const D: usize, X: Executor>(s: &CpuSolver<T, D, X>, z: &Sizes) -> Work {
        let carry = z.particles(2.0 * z.s + 3.0 * z.v(), 1.0 + 2.0 * z.d);
        if s.dfsph.restored {
            carry + apply(z) + z.particles(2.0 * z.s, 0.0)
        } else {
            carry
        }
    }

    /// The divergence solve's finish.
    pub(crate) fn divergence_finish<T: Real, const D: usize, X: Executor>(
        s: &CpuSolver<T, D, X>,
    ) -> Work {
        finish(s, &Sizes::of(s))
    }

    /// The density solve's finish, and the pressures that acted, `(kappa +
    /// kappa_div / dt) rho^2` (both stiffnesses and the density read, the
    /// pressure written).
    pub(crate) fn density_finish<T: Real, const D: usize, X: Executor>(
        s: &CpuSolver<T, D, X>,
    ) -> Work {
        let z = Sizes::of(s);
        finish(s, &z) + z.particles(4.0 * z.s, 4.0)
    }

    /// A Krylov solve (`dfsph/krylov.rs`): the set-up (scaled diagonal,
    /// active set), faer's products with the operator (each converting its
    /// `f64` vector to and from the solver's precision), each active-set
    /// pass's start (right-hand side, iterate, stopping norm) and close
    /// (projection, apply, error), the restored best pass's apply, the
    /// Jacobi sweeps it finished with; and faer's vector work per Krylov
    /// iteration on `f64` vectors, estimated from the algorithms: BiCGSTAB
    /// six updates, four dot products and two preconditioner applications
    /// (22 operations and 240 bytes a particle), the conjugate gradient
    /// three, two and one (11 and 120).
    pub(crate) fn krylov_solve<T: Real, const D: usize, X: Executor>(
        s: &CpuSolver<T, D, X>,
    ) -> Work {
        let z = Sizes::of(s);
        let counts = s.dfsph.krylov;
        let report = s.dfsph.reports[crate::scheme::dfsph::report_slot(s.dfsph.solve)];
        let sweeps = f64::from(report.jacobi_sweeps);
        let krylov_iterations = f64::from(report.iterations) - sweeps;
        let conversions = z.particles(16.0 + 2.0 * z.s, 3.0);
        let product = apply(&z) + conversions;
        let pass = z.particles(3.0 * (8.0 + z.s) + 2.0 * z.s, 6.0) + apply(&z) + error(&z);
        let vector = match s.model.scheme {
            sph_core::model::SchemeKind::Dfsph(d)
                if d.linear_solver == sph_core::scene::LinearSolver::ConjugateGradient =>
            {
                z.particles(120.0, 11.0)
            }
            _ => z.particles(240.0, 22.0),
        };
        let restored = if counts.restored {
            apply(&z)
        } else {
            Work::default()
        };
        z.particles(2.0 * z.s + 9.0, 2.0)
            + product * counts.products as f64
            + pass * f64::from(counts.passes)
            + restored
            + (update(s) + apply(&z) + error(&z)) * sweeps
            + vector * krylov_iterations.max(0.0)
    }

    /// The prediction `v* = (v + dt a) relax`.
    pub(crate) fn predict<T: Real, const D: usize, X: Executor>(s: &CpuSolver<T, D, X>) -> Work {
        let z = Sizes::of(s);
        z.particles(3.0 * z.v(), 3.0 * z.d)
    }

    /// The transported density: `D` of the corrected velocities, and each
    /// particle's update.
    pub(crate) fn transported_density<T: Real, const D: usize, X: Executor>(
        s: &CpuSolver<T, D, X>,
    ) -> Work {
        let z = Sizes::of(s);
        divergence(&z, false) + z.particles(3.0 * z.s, 2.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Serial;
    use crate::scheme::{Node, for_model};
    use sph_core::Solver;
    use sph_core::scene::Scene;

    fn names_without_work<S>(nodes: &[Node<S>], out: &mut Vec<&'static str>) {
        for n in nodes {
            match n {
                Node::Stage(s) if s.work.is_none() => out.push(s.name),
                Node::Stage(_) => {}
                Node::Iterate(it) => names_without_work(&it.body, out),
            }
        }
    }

    fn scene(toml: &str) -> Scene {
        Scene::from_toml_str(toml).unwrap_or_else(|e| panic!("{e}"))
    }

    /// Contract: every stage of the built-in schemes (Jacobi's DFSPH; the
    /// Krylov stage is documented as missing) has a work model, so that
    /// no stage's time is read against the limits without its work.
    #[test]
    fn every_stage_of_the_shipped_schemes_is_counted() {
        for toml in [
            include_str!("../../../scenes/dam-break-2d.toml"),
            include_str!("../../../scenes/dam-break-2d-dfsph.toml"),
            include_str!("../../../scenes/hydrostatic-2d-dfsph.toml"),
            include_str!("../../../scenes/taylor-green-2d.toml"),
            include_str!("../../../scenes/taylor-green-2d-dfsph.toml"),
        ] {
            let s = CpuSolver::<f64, 2, Serial>::new(&scene(toml), Serial)
                .unwrap_or_else(|e| panic!("{e}"));
            let scheme = for_model::<f64, 2, Serial>(&s.model);
            let mut missing = Vec::new();
            names_without_work(&scheme.nodes, &mut missing);
            assert!(missing.is_empty(), "{}: {missing:?}", scheme.name);
        }
    }

    /// Contract: the Krylov solves' stage is counted from what the solve
    /// did: BiCGSTAB's products with the operator (two an iteration, at
    /// least) and its active-set passes, each product's apply in the
    /// stage's bytes.
    #[test]
    fn the_krylov_stage_counts_its_products() {
        use sph_core::scene::{LinearSolver, PressureSolver};
        let mut scene = scene(include_str!("../../../scenes/dam-break-2d-dfsph.toml"));
        if let PressureSolver::Dfsph { linear_solver, .. } = &mut scene.physics.pressure {
            *linear_solver = LinearSolver::Bicgstab;
        }
        let mut s =
            CpuSolver::<f64, 2, Serial>::new(&scene, Serial).unwrap_or_else(|e| panic!("{e}"));
        let scheme = for_model::<f64, 2, Serial>(&s.model);
        let mut missing = Vec::new();
        names_without_work(&scheme.nodes, &mut missing);
        assert!(missing.is_empty(), "{missing:?}");
        for _ in 0..3 {
            s.step().unwrap_or_else(|e| panic!("{e}"));
        }
        let report = s.dfsph.reports[1];
        let krylov = s.dfsph.krylov;
        let iterations = u64::from(report.iterations - report.jacobi_sweeps);
        assert!(iterations > 0, "{report:?}");
        assert!(krylov.products >= 2 * iterations, "{krylov:?} {report:?}");
        assert!(krylov.passes >= 1, "{krylov:?}");
        let times = s.stage_times();
        let solve = times.iter().find(|t| t.name == "density solve");
        let solve = solve.unwrap_or_else(|| panic!("{times:?}"));
        let pairs = s.neighbours.pairs() as f64;
        // Each product walks the gradient cache (16 bytes a pair in 2D f64)
        // and the lists twice.
        assert!(
            solve.bytes >= 2.0 * krylov.products as f64 * 20.0 * pairs,
            "{solve:?}"
        );
    }

    /// Contract: the stage clocks carry the models' counts, which follow
    /// the module's rules: the summed density of a step, summed by the
    /// neighbour search, is there `W + 3` operations a pair (root, kernel,
    /// product and sum on the filter's squared distances) and the sums
    /// written; the density stage reads them, writes densities and
    /// pressures and adds the walls' share (four reals and one operation a
    /// particle, and the equation of state's three); the search counts its
    /// candidates, at least the pairs kept.
    #[test]
    fn the_clocks_carry_the_counted_work() {
        let toml = include_str!("../../../scenes/dam-break-2d.toml");
        let mut s = CpuSolver::<f32, 2, Serial>::new(&scene(toml), Serial)
            .unwrap_or_else(|e| panic!("{e}"));
        s.step().unwrap_or_else(|e| panic!("{e}"));
        assert!(s.neighbours.has_sums());
        let (n, pairs) = (s.x.len() as f64, s.neighbours.pairs() as f64);
        let times = s.stage_times();
        let density = times.iter().find(|t| t.name == "density");
        let density = density.unwrap_or_else(|| panic!("{times:?}"));
        let w = s.model.density.kernel.kind().flops().w;
        assert_eq!(density.bytes, n * 16.0);
        assert_eq!(density.flops, n * (1.0 + 3.0));
        let search = times.iter().find(|t| t.name == "neighbours");
        let search = search.unwrap_or_else(|| panic!("{times:?}"));
        let candidates = s.neighbours.candidates() as f64;
        assert!(candidates >= pairs, "{candidates} < {pairs}");
        assert!(
            search.flops >= candidates * 5.0 + pairs * (w + 3.0),
            "{search:?}"
        );
        for t in &times {
            assert!(t.bytes >= 0.0 && t.flops >= 0.0, "{t:?}");
        }
        let forces = times.iter().find(|t| t.name == "forces");
        assert!(forces.is_some_and(|f| f.flops > search.flops), "{times:?}");
    }
}
