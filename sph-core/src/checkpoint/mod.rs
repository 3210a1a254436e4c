//! Checkpoints: a solver's state and what its run needs to go on, in one
//! versioned, checksummed file.
//!
//! Layout (little-endian):
//!
//! | bytes | what |
//! |---|---|
//! | 8 | [`MAGIC`] |
//! | 4 | format [`VERSION`] |
//! | 8 | body length `L` |
//! | `L` | body: the resolved scene (TOML), backend, precision, dimension, the [`SolverState`], the caller's run record |
//! | 4 | CRC-32 (IEEE) of every byte before it |
//!
//! [`decode`] checks the magic, version, length and checksum before it
//! reads the body, bounds every count by the bytes that are left (a corrupt
//! count allocates nothing), and checks the state
//! ([`SolverState::check`]) against its own particle count: a foreign,
//! truncated or corrupted file is an error naming what is wrong, never a
//! panic. Writing the file atomically is the caller's part.

mod codec;

use crate::{NeighbourStats, SolveStats, SolverState, StepStats};
use codec::{Reader, Writer};
use nalgebra::SVector;
use thiserror::Error;

/// The first bytes of every checkpoint.
pub const MAGIC: [u8; 8] = *b"SPHCKPT\0";

/// The format version this build writes; it also reads [`OLDEST_VERSION`]
/// and every version between.
pub const VERSION: u32 = 2;

/// The oldest format version this build reads (version 1 lacks the
/// pressure solves' statistics, which it reads as none).
pub const OLDEST_VERSION: u32 = 1;

/// Bytes before the body: magic, version, body length.
const HEADER: usize = 8 + 4 + 8;

/// Why a checkpoint cannot be read.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum CheckpointError {
    /// The file does not start with [`MAGIC`].
    #[error("not an sph checkpoint (it does not start with the checkpoint signature)")]
    Foreign,
    /// Written in a format version this build does not read.
    #[error(
        "checkpoint format version {found}; this sph reads versions {OLDEST_VERSION} to {VERSION}"
    )]
    Version {
        /// The file's version.
        found: u32,
    },
    /// The file ends before what its header or a count promises.
    #[error("truncated: {0}")]
    Truncated(String),
    /// The bytes are not those that were written.
    #[error("corrupted: checksum {stored:08x} stored, {computed:08x} computed")]
    Checksum {
        /// The checksum in the file.
        stored: u32,
        /// The checksum of the file's bytes.
        computed: u32,
    },
    /// The checksum holds but a value is impossible (a bug, or a forged
    /// file).
    #[error("malformed: {0}")]
    Malformed(String),
}

/// A solver state of either dimension.
#[derive(Clone, Debug, PartialEq)]
pub enum AnyState {
    /// 2D.
    D2(SolverState<2>),
    /// 3D.
    D3(SolverState<3>),
}

impl AnyState {
    /// `state` as the state of its dimension; `None` for dimensions other
    /// than 2 and 3.
    #[must_use]
    pub fn new<const D: usize>(state: SolverState<D>) -> Option<Self> {
        let boxed: Box<dyn std::any::Any> = Box::new(state);
        match boxed.downcast::<SolverState<2>>() {
            Ok(s) => Some(AnyState::D2(*s)),
            Err(b) => b
                .downcast::<SolverState<3>>()
                .ok()
                .map(|s| AnyState::D3(*s)),
        }
    }

    /// The state, if it is of dimension `D`.
    #[must_use]
    pub fn get<const D: usize>(&self) -> Option<&SolverState<D>> {
        let any: &dyn std::any::Any = match self {
            AnyState::D2(s) => s,
            AnyState::D3(s) => s,
        };
        any.downcast_ref::<SolverState<D>>()
    }

    /// The dimension.
    #[must_use]
    pub fn dim(&self) -> usize {
        match self {
            AnyState::D2(_) => 2,
            AnyState::D3(_) => 3,
        }
    }

    /// Simulated time.
    #[must_use]
    pub fn time(&self) -> f64 {
        match self {
            AnyState::D2(s) => s.time,
            AnyState::D3(s) => s.time,
        }
    }

    /// The latest step's statistics.
    #[must_use]
    pub fn stats(&self) -> StepStats {
        match self {
            AnyState::D2(s) => s.stats,
            AnyState::D3(s) => s.stats,
        }
    }
}

/// Everything a run needs to go on from where it stopped.
#[derive(Clone, Debug, PartialEq)]
pub struct Checkpoint {
    /// The resolved scene the run was built from, as TOML.
    pub scene: String,
    /// The backend that wrote it (`"serial"`, `"rayon"`, `"gpu"`).
    pub backend: String,
    /// The precision it computed in (`"f32"`, `"f64"`).
    pub precision: String,
    /// The solver's state.
    pub state: AnyState,
    /// The caller's record of the run (frames written, timings), opaque
    /// here.
    pub run: Vec<u8>,
}

impl Checkpoint {
    /// The file's bytes.
    #[must_use]
    pub fn encode(&self) -> Vec<u8> {
        let mut body = Writer::default();
        body.bytes(self.scene.as_bytes());
        body.bytes(self.backend.as_bytes());
        body.bytes(self.precision.as_bytes());
        body.u32(self.state.dim() as u32);
        match &self.state {
            AnyState::D2(s) => put_state(&mut body, s),
            AnyState::D3(s) => put_state(&mut body, s),
        }
        body.bytes(&self.run);
        let mut out = Vec::with_capacity(HEADER + body.bytes.len() + 4);
        out.extend_from_slice(&MAGIC);
        out.extend_from_slice(&VERSION.to_le_bytes());
        out.extend_from_slice(&(body.bytes.len() as u64).to_le_bytes());
        out.extend_from_slice(&body.bytes);
        let crc = crc32fast::hash(&out);
        out.extend_from_slice(&crc.to_le_bytes());
        out
    }
}

/// Reads a checkpoint from its file's bytes.
pub fn decode(bytes: &[u8]) -> Result<Checkpoint, CheckpointError> {
    if bytes.len() < MAGIC.len() || bytes[..MAGIC.len()] != MAGIC {
        return Err(CheckpointError::Foreign);
    }
    let mut head = Reader::new(&bytes[MAGIC.len()..]);
    let version = head.u32("the format version")?;
    if !(OLDEST_VERSION..=VERSION).contains(&version) {
        return Err(CheckpointError::Version { found: version });
    }
    let len = head.u64("the body length")?;
    let expected = usize::try_from(len)
        .ok()
        .and_then(|l| l.checked_add(HEADER + 4));
    match expected {
        Some(e) if e == bytes.len() => {}
        Some(e) if e > bytes.len() => {
            return Err(CheckpointError::Truncated(format!(
                "{} bytes, the header promises {e}",
                bytes.len()
            )));
        }
        _ => {
            return Err(CheckpointError::Malformed(format!(
                "{} bytes, the header promises {}",
                bytes.len(),
                expected.map_or_else(|| "more than fit in memory".to_owned(), |e| e.to_string())
            )));
        }
    }
    let (data, tail) = bytes.split_at(bytes.len() - 4);
    let stored = u32::from_le_bytes([tail[0], tail[1], tail[2], tail[3]]);
    let computed = crc32fast::hash(data);
    if stored != computed {
        return Err(CheckpointError::Checksum { stored, computed });
    }
    let mut r = Reader::new(&data[HEADER..]);
    let scene = r.string("the scene")?;
    let backend = r.string("the backend")?;
    let precision = r.string("the precision")?;
    let state = match r.u32("the dimension")? {
        2 => AnyState::D2(get_state(&mut r, version)?),
        3 => AnyState::D3(get_state(&mut r, version)?),
        d => return Err(CheckpointError::Malformed(format!("dimension {d}"))),
    };
    let run = r.bytes("the run record")?.to_vec();
    if r.remaining() != 0 {
        return Err(CheckpointError::Malformed(format!(
            "{} bytes after the run record",
            r.remaining()
        )));
    }
    Ok(Checkpoint {
        scene,
        backend,
        precision,
        state,
        run,
    })
}

fn put_stats(w: &mut Writer, s: &StepStats) {
    w.u64(s.step);
    w.f64s([s.time, s.dt, s.dt_min, s.dt_max]);
    w.u32(s.neighbours.min);
    w.f64(s.neighbours.mean);
    w.u32(s.neighbours.max);
    w.f64s([s.max_speed, s.max_density_error, s.mean_density_error]);
    w.u64(s.guard_activations);
    w.u64(s.particles_outside);
    w.u32(s.iterations);
    for solve in [&s.divergence_solve, &s.density_solve] {
        w.u32(solve.iterations);
        w.f64(solve.error);
        w.u32(u32::from(solve.converged));
    }
    w.u64(s.unconverged_solves);
    w.u64(s.solve_iterations);
}

fn get_solve(r: &mut Reader<'_>, w: &str) -> Result<SolveStats, CheckpointError> {
    Ok(SolveStats {
        iterations: r.u32(w)?,
        error: r.f64(w)?,
        converged: r.u32(w)? != 0,
    })
}

fn get_stats(r: &mut Reader<'_>, version: u32) -> Result<StepStats, CheckpointError> {
    let w = "the step statistics";
    let mut stats = StepStats {
        step: r.u64(w)?,
        time: r.f64(w)?,
        dt: r.f64(w)?,
        dt_min: r.f64(w)?,
        dt_max: r.f64(w)?,
        neighbours: NeighbourStats {
            min: r.u32(w)?,
            mean: r.f64(w)?,
            max: r.u32(w)?,
        },
        max_speed: r.f64(w)?,
        max_density_error: r.f64(w)?,
        mean_density_error: r.f64(w)?,
        guard_activations: r.u64(w)?,
        particles_outside: r.u64(w)?,
        iterations: r.u32(w)?,
        ..StepStats::default()
    };
    if version >= 2 {
        stats.divergence_solve = get_solve(r, w)?;
        stats.density_solve = get_solve(r, w)?;
        stats.unconverged_solves = r.u64(w)?;
        stats.solve_iterations = r.u64(w)?;
    }
    Ok(stats)
}

fn put_state<const D: usize>(w: &mut Writer, s: &SolverState<D>) {
    w.f64(s.time);
    put_stats(w, &s.stats);
    w.u64(s.ids.len() as u64);
    for &id in &s.ids {
        w.u32(id);
    }
    for v in s.positions.iter().chain(&s.velocities) {
        w.f64s(v.iter().copied());
    }
    w.f64s(s.masses.iter().copied());
    w.f64s(s.densities.iter().copied());
    w.f64s(s.pressures.iter().copied());
    w.u64(s.carried.len() as u64);
    w.f64s(s.carried.iter().copied());
}

fn get_state<const D: usize>(
    r: &mut Reader<'_>,
    version: u32,
) -> Result<SolverState<D>, CheckpointError> {
    let time = r.f64("the time")?;
    let stats = get_stats(r, version)?;
    // Each particle holds an id and 2 D + 3 reals.
    let n = r.count(4 + 8 * (2 * D + 3), "the particles")?;
    let ids = r.u32s(n, "the ids")?;
    let mut vectors = |what: &str| -> Result<Vec<SVector<f64, D>>, CheckpointError> {
        let flat = r.f64s(n * D, what)?;
        Ok(flat
            .chunks_exact(D)
            .map(SVector::<f64, D>::from_column_slice)
            .collect())
    };
    let positions = vectors("the positions")?;
    let velocities = vectors("the velocities")?;
    let masses = r.f64s(n, "the masses")?;
    let densities = r.f64s(n, "the densities")?;
    let pressures = r.f64s(n, "the pressures")?;
    let carried_len = r.count(8, "the carried field")?;
    let carried = r.f64s(carried_len, "the carried field")?;
    let state = SolverState {
        time,
        stats,
        ids,
        positions,
        velocities,
        masses,
        densities,
        pressures,
        carried,
    };
    state
        .check(n, carried_len.checked_div(n).unwrap_or(0))
        .map_err(|e| CheckpointError::Malformed(e.to_string()))?;
    Ok(state)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Checkpoint {
        let n = 3;
        Checkpoint {
            scene: "name = \"x\"".into(),
            backend: "serial".into(),
            precision: "f64".into(),
            state: AnyState::D2(SolverState {
                time: 0.25,
                stats: StepStats {
                    step: 7,
                    dt_min: f64::INFINITY,
                    ..StepStats::default()
                },
                ids: vec![2, 0, 1],
                positions: (0..n).map(|k| SVector::from([k as f64, 0.1])).collect(),
                velocities: vec![SVector::from([0.5, -0.5]); n],
                masses: vec![1.0; n],
                densities: vec![1000.0, 1001.0, 999.0],
                pressures: vec![0.0, 1.0, -1.0],
                carried: Vec::new(),
            }),
            run: b"{}".to_vec(),
        }
    }

    /// Contract: what is encoded decodes to the same values, bit for bit.
    #[test]
    fn round_trip_is_exact() {
        let c = sample();
        assert_eq!(decode(&c.encode()).unwrap(), c);
    }

    /// Contract: every flipped byte and every truncation is an error, never
    /// a panic and never a different checkpoint.
    #[test]
    fn every_corruption_and_truncation_is_refused() {
        let bytes = sample().encode();
        for k in 0..bytes.len() {
            let mut b = bytes.clone();
            b[k] ^= 0x55;
            assert!(decode(&b).is_err(), "byte {k} flipped was accepted");
            assert!(
                decode(&bytes[..k]).is_err(),
                "truncation to {k} bytes was accepted"
            );
        }
    }

    /// Contract: a file that is not a checkpoint, and one of another
    /// version, say so.
    #[test]
    fn foreign_files_and_versions_are_named() {
        assert_eq!(decode(b"name = \"x\"\n"), Err(CheckpointError::Foreign));
        let mut b = sample().encode();
        b[8] = 9;
        assert_eq!(decode(&b), Err(CheckpointError::Version { found: 9 }));
    }
}
