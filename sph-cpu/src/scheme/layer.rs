//! The scheme layer: stages, iterations and the runner.

use sph_core::{SolverError, StageTime};
use std::fmt;
use std::time::Instant;

/// What a stage does to the solver state `S`.
pub type StageFn<S> = fn(&mut S) -> Result<(), SolverError>;

/// The work a stage has just done, as its model counts it from the state
/// it left (particle and pair counts, the options that ran).
pub type WorkFn<S> = fn(&S) -> Work;

/// Memory traffic and arithmetic, as a work model counts them
/// ([`sph_core::StageTime`]'s `bytes` and `flops`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Work {
    /// Bytes moved.
    pub bytes: f64,
    /// Floating-point operations.
    pub flops: f64,
}

impl std::ops::Add for Work {
    type Output = Work;
    fn add(self, o: Work) -> Work {
        Work {
            bytes: self.bytes + o.bytes,
            flops: self.flops + o.flops,
        }
    }
}

impl std::ops::Mul<f64> for Work {
    type Output = Work;
    fn mul(self, k: f64) -> Work {
        Work {
            bytes: self.bytes * k,
            flops: self.flops * k,
        }
    }
}

/// One named stage of a step.
pub struct Stage<S> {
    /// Its name (`"density"`, `"forces"`, ...), for profiles and errors.
    pub name: &'static str,
    /// What it does.
    pub run: StageFn<S>,
    /// Its work model, where it has one: evaluated after each run that
    /// succeeded and added to the stage's clock.
    pub work: Option<WorkFn<S>>,
}

/// A group of stages repeated until its convergence measure falls to its
/// tolerance, or `max_iterations` times: at least once.
pub struct Iteration<S> {
    /// Its name (`"pressure solve"`).
    pub name: &'static str,
    /// The stages of one iteration, in order.
    pub body: Vec<Node<S>>,
    /// The convergence measure after an iteration.
    pub residual: fn(&S) -> f64,
    /// Converged when the residual is at most this.
    pub tolerance: f64,
    /// The most iterations one step takes.
    pub max_iterations: u32,
}

/// A stage, or an iterated group of them.
pub enum Node<S> {
    /// One stage.
    Stage(Stage<S>),
    /// A repeated group.
    Iterate(Iteration<S>),
}

/// How an iterated group ended in the latest step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct IterationReport {
    /// Iterations taken.
    pub iterations: u32,
    /// The residual after the last one.
    pub residual: f64,
    /// Whether it reached the tolerance (rather than the maximum count).
    pub converged: bool,
}

/// A time-stepping scheme: its name and its nodes, run in order each step.
pub struct Scheme<S> {
    /// The scheme's name (`"wcsph"`).
    pub name: &'static str,
    /// The step, in order.
    pub nodes: Vec<Node<S>>,
}

impl<S> Node<S> {
    /// A stage named `name` that runs `run`.
    #[must_use]
    pub fn stage(name: &'static str, run: StageFn<S>) -> Self {
        Node::Stage(Stage {
            name,
            run,
            work: None,
        })
    }

    /// A stage named `name` that runs `run`, whose work `work` counts.
    #[must_use]
    pub fn counted(name: &'static str, run: StageFn<S>, work: WorkFn<S>) -> Self {
        Node::Stage(Stage {
            name,
            run,
            work: Some(work),
        })
    }
}

impl<S> Scheme<S> {
    /// Runs one step: every node in order. Returns the report of each
    /// iterated group, in order; the first error stops the step.
    pub fn run(&self, state: &mut S) -> Result<Vec<IterationReport>, SolverError> {
        self.run_timed(state, &mut self.stage_clocks())
    }

    /// As [`run`](Self::run), adding each stage's wall time and run count
    /// to `clocks`, which [`stage_clocks`](Self::stage_clocks) made (one
    /// per stage, in order). A stage that fails is timed too.
    pub fn run_timed(
        &self,
        state: &mut S,
        clocks: &mut [StageTime],
    ) -> Result<Vec<IterationReport>, SolverError> {
        let mut reports = Vec::new();
        run_nodes(&self.nodes, state, &mut reports, clocks)?;
        Ok(reports)
    }

    /// One zeroed clock per stage, in the order the step runs them (an
    /// iteration's stages where it stands), each named as `"iteration /
    /// stage"` inside an iteration.
    #[must_use]
    pub fn stage_clocks(&self) -> Vec<StageTime> {
        let mut clocks = Vec::new();
        stage_names(&self.nodes, "", &mut clocks);
        clocks
    }

    /// The names of the stages, in order, an iteration's as
    /// `name[body, ...]`.
    #[must_use]
    pub fn outline(&self) -> Vec<String> {
        outline(&self.nodes)
    }
}

fn stage_names<S>(nodes: &[Node<S>], prefix: &str, out: &mut Vec<StageTime>) {
    for node in nodes {
        match node {
            Node::Stage(stage) => out.push(StageTime {
                name: format!("{prefix}{}", stage.name),
                ..StageTime::default()
            }),
            Node::Iterate(it) => stage_names(&it.body, &format!("{prefix}{} / ", it.name), out),
        }
    }
}

/// The stages in `nodes`, an iteration's included.
fn stage_count<S>(nodes: &[Node<S>]) -> usize {
    nodes
        .iter()
        .map(|n| match n {
            Node::Stage(_) => 1,
            Node::Iterate(it) => stage_count(&it.body),
        })
        .sum()
}

fn run_nodes<S>(
    nodes: &[Node<S>],
    state: &mut S,
    reports: &mut Vec<IterationReport>,
    clocks: &mut [StageTime],
) -> Result<(), SolverError> {
    let mut slot = 0;
    for node in nodes {
        match node {
            Node::Stage(stage) => {
                let started = Instant::now();
                let result = (stage.run)(state);
                if let Some(clock) = clocks.get_mut(slot) {
                    clock.seconds += started.elapsed().as_secs_f64();
                    clock.runs += 1;
                    if let (Some(work), Ok(())) = (stage.work, &result) {
                        let w = work(state);
                        clock.bytes += w.bytes;
                        clock.flops += w.flops;
                    }
                }
                slot += 1;
                result?;
            }
            Node::Iterate(it) => {
                let count = stage_count(&it.body);
                let body_clocks = clocks.get_mut(slot..slot + count).unwrap_or_default();
                slot += count;
                let mut report = IterationReport::default();
                let at = reports.len();
                reports.push(report);
                loop {
                    run_nodes(&it.body, state, reports, body_clocks)?;
                    report.iterations += 1;
                    report.residual = (it.residual)(state);
                    report.converged = report.residual <= it.tolerance;
                    if report.converged || report.iterations >= it.max_iterations.max(1) {
                        break;
                    }
                }
                reports[at] = report;
            }
        }
    }
    Ok(())
}

fn outline<S>(nodes: &[Node<S>]) -> Vec<String> {
    nodes
        .iter()
        .map(|n| match n {
            Node::Stage(s) => s.name.to_owned(),
            Node::Iterate(it) => format!("{}[{}]", it.name, outline(&it.body).join(", ")),
        })
        .collect()
}

impl<S> fmt::Debug for Stage<S> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name)
    }
}

impl<S> fmt::Debug for Iteration<S> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}[{}] (tolerance {:e}, at most {})",
            self.name,
            outline(&self.body).join(", "),
            self.tolerance,
            self.max_iterations
        )
    }
}

impl<S> fmt::Debug for Node<S> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Node::Stage(s) => s.fmt(f),
            Node::Iterate(it) => it.fmt(f),
        }
    }
}

impl<S> fmt::Debug for Scheme<S> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.name, self.outline().join(", "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A counter halving a residual each iteration.
    #[derive(Default)]
    struct Toy {
        log: Vec<&'static str>,
        residual: f64,
    }

    fn halve(t: &mut Toy) -> Result<(), SolverError> {
        t.log.push("halve");
        t.residual *= 0.5;
        Ok(())
    }

    fn start(t: &mut Toy) -> Result<(), SolverError> {
        t.log.push("start");
        t.residual = 1.0;
        Ok(())
    }

    fn scheme(tolerance: f64, max_iterations: u32) -> Scheme<Toy> {
        Scheme {
            name: "toy",
            nodes: vec![
                Node::stage("start", start),
                Node::Iterate(Iteration {
                    name: "solve",
                    body: vec![Node::stage("halve", halve)],
                    residual: |t| t.residual,
                    tolerance,
                    max_iterations,
                }),
            ],
        }
    }

    #[test]
    fn iteration_stops_at_the_tolerance_or_the_maximum() {
        let mut t = Toy::default();
        let r = scheme(0.1, 100).run(&mut t).unwrap_or_default();
        // 1/2, 1/4, 1/8, 1/16 <= 0.1: four iterations.
        assert_eq!(r[0].iterations, 4);
        assert!(r[0].converged);
        assert_eq!(t.log.len(), 5);
        let mut t = Toy::default();
        let r = scheme(1e-9, 3).run(&mut t).unwrap_or_default();
        assert_eq!((r[0].iterations, r[0].converged), (3, false));
        assert_eq!(t.residual, 0.125);
        assert_eq!(format!("{:?}", scheme(0.1, 1)), "toy: start, solve[halve]");
    }

    fn sleep(t: &mut Toy) -> Result<(), SolverError> {
        t.log.push("sleep");
        std::thread::sleep(std::time::Duration::from_millis(5));
        Ok(())
    }

    #[test]
    fn each_stage_is_timed_on_its_own_clock() {
        // Contract: one clock per stage, in the order the step runs them,
        // an iteration's stages named after it and counted per iteration;
        // a stage's time is its own (the sleeping stage holds the 5 ms of
        // each of its runs, the others far less).
        let mut s = scheme(0.1, 100);
        s.nodes.push(Node::stage("sleep", sleep));
        let mut clocks = s.stage_clocks();
        let names: Vec<&str> = clocks.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(names, ["start", "solve / halve", "sleep"]);
        let mut t = Toy::default();
        for _ in 0..2 {
            s.run_timed(&mut t, &mut clocks).unwrap_or_default();
        }
        let runs: Vec<u64> = clocks.iter().map(|c| c.runs).collect();
        assert_eq!(runs, [2, 8, 2]);
        assert!(clocks[2].seconds >= 0.010, "{clocks:?}");
        assert!(clocks[0].seconds + clocks[1].seconds < clocks[2].seconds);
    }
}
