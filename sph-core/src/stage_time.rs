//! Where a solver's wall time goes: the time spent in each stage of its
//! scheme, for backends that time their stages.

/// The wall time one stage of a scheme has taken since the solver was
/// built ([`crate::Solver::stage_times`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StageTime {
    /// The stage's name, its iteration's before it where it runs in one
    /// (`"density solve / sweep"`).
    pub name: String,
    /// Wall time spent in the stage, summed over its runs (s).
    pub seconds: f64,
    /// How many times it ran (an iteration's stages once per iteration).
    pub runs: u64,
    /// The memory traffic its work model counts over those runs (bytes):
    /// each particle array it reads or writes once, the neighbour lists
    /// and per-pair caches it walks once, neighbours' values gathered
    /// from cache (the least it must move). 0 where the backend has no
    /// model for the stage.
    pub bytes: f64,
    /// The floating-point operations its work model counts over those
    /// runs: each `+ - * /`, square root and library function as written
    /// in its loops, one. 0 where the backend has no model.
    pub flops: f64,
}

/// The time each stage took between two readings of
/// [`crate::Solver::stage_times`] (`after` less `before`, matched by
/// position; stages missing from `before` count from zero).
#[must_use]
pub fn stage_time_between(before: &[StageTime], after: &[StageTime]) -> Vec<StageTime> {
    after
        .iter()
        .enumerate()
        .map(|(k, a)| {
            let b = before.get(k).filter(|b| b.name == a.name);
            StageTime {
                name: a.name.clone(),
                seconds: a.seconds - b.map_or(0.0, |b| b.seconds),
                runs: a.runs - b.map_or(0, |b| b.runs),
                bytes: a.bytes - b.map_or(0.0, |b| b.bytes),
                flops: a.flops - b.map_or(0.0, |b| b.flops),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t(name: &str, seconds: f64, runs: u64) -> StageTime {
        StageTime {
            name: name.into(),
            seconds,
            runs,
            bytes: 8.0 * seconds,
            flops: 4.0 * runs as f64,
        }
    }

    #[test]
    fn the_time_between_two_readings_is_their_difference_by_stage() {
        let before = [t("neighbours", 1.0, 10), t("forces", 2.0, 10)];
        let after = [
            t("neighbours", 1.5, 12),
            t("forces", 2.25, 12),
            t("new", 0.5, 1),
        ];
        let d = stage_time_between(&before, &after);
        assert_eq!(
            d,
            vec![
                t("neighbours", 0.5, 2),
                t("forces", 0.25, 2),
                t("new", 0.5, 1)
            ]
        );
        // A reading of another scheme's stages counts from zero.
        assert_eq!(
            stage_time_between(&[t("other", 9.0, 9)], &after[..1]),
            vec![after[0].clone()]
        );
    }
}
