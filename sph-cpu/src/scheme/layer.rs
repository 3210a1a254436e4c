//! The scheme layer: stages, iterations and the runner.

use sph_core::SolverError;
use std::fmt;

/// What a stage does to the solver state `S`.
pub type StageFn<S> = fn(&mut S) -> Result<(), SolverError>;

/// One named stage of a step.
pub struct Stage<S> {
    /// Its name (`"density"`, `"forces"`, ...), for profiles and errors.
    pub name: &'static str,
    /// What it does.
    pub run: StageFn<S>,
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
        Node::Stage(Stage { name, run })
    }
}

impl<S> Scheme<S> {
    /// Runs one step: every node in order. Returns the report of each
    /// iterated group, in order; the first error stops the step.
    pub fn run(&self, state: &mut S) -> Result<Vec<IterationReport>, SolverError> {
        let mut reports = Vec::new();
        run_nodes(&self.nodes, state, &mut reports)?;
        Ok(reports)
    }

    /// The names of the stages, in order, an iteration's as
    /// `name[body, ...]`.
    #[must_use]
    pub fn outline(&self) -> Vec<String> {
        outline(&self.nodes)
    }
}

fn run_nodes<S>(
    nodes: &[Node<S>],
    state: &mut S,
    reports: &mut Vec<IterationReport>,
) -> Result<(), SolverError> {
    for node in nodes {
        match node {
            Node::Stage(stage) => (stage.run)(state)?,
            Node::Iterate(it) => {
                let mut report = IterationReport::default();
                let slot = reports.len();
                reports.push(report);
                loop {
                    run_nodes(&it.body, state, reports)?;
                    report.iterations += 1;
                    report.residual = (it.residual)(state);
                    report.converged = report.residual <= it.tolerance;
                    if report.converged || report.iterations >= it.max_iterations.max(1) {
                        break;
                    }
                }
                reports[slot] = report;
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
}
