//! The shape of one design's job graph, as data: which stages a design needs, in
//! what order, and what each job's input is. The coordinator builds the graph from
//! this without linking any physics; the worker's recipe interprets each stage.
//!
//! Built-in analysis: `trim` → [`stability`, ten `perturb`] → `assemble`. The
//! stability job (Floquet, Eq. 5) and the ten perturbations (central differences
//! in u, w, q, θ1s, θ0) need only the trim's output, are independent of each
//! other and run in parallel; `assemble`'s output is the design's
//! [`Evaluation`](crate::Evaluation). External analysis: one `external` job whose
//! output is the `Evaluation`.
//!
//! Node order of the built-in graph (13 nodes): 0 `trim`; 1 `stability`; 2..=11
//! `perturb` 0..=9; 12 `assemble`, whose parents are, in this order, the trim
//! (node 0), the stability (node 1) and the ten perturbations in index order
//! (nodes 2..=11). The stability job comes first among the trim's children, so it
//! gets the lower job id and, as the longest of them, is leased first.

use crate::design::Design;
use crate::jobs::JobKind;
use crate::study::{AnalysisChoice, StudySpec};
use serde::{Deserialize, Serialize};

/// Number of finite-difference perturbation jobs per design: ± each of u, w, q,
/// θ1s, θ0.
pub const PERTURBATIONS: u32 = 10;

/// One stage of a design's evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(tag = "stage", rename_all = "snake_case", deny_unknown_fields)]
pub enum Stage {
    /// Trim, periodic response, mode frequencies and root loads (the design's and
    /// the baseline design's).
    Trim,
    /// Floquet stability about the trim (Eq. 5): the characteristic exponents.
    Stability,
    /// Perturbation `index` in 0..PERTURBATIONS: variable `index / 2` of (u, w, q,
    /// θ1s, θ0), sign + for even `index`, − for odd.
    Perturb { index: u32 },
    /// Derivatives, four-state model, T_F, objective and constraints.
    Assemble,
    /// An external analysis command (from the worker's own configuration).
    External,
    /// A study with several flight conditions: the design's evaluation from each
    /// condition's (`rotor_api::conditions::combine`).
    Combine,
    /// One flight condition's whole evaluation in one job (or a one-condition
    /// study's): trim, stability, the perturbations and the assembly one after
    /// another in the worker's process, with the same functions and the same JSON
    /// hand-offs as the staged graph, so its output is the `assemble` job's bit for
    /// bit ([`Granularity::Conditions`]).
    Condition,
}

impl Stage {
    /// The job kind a worker leases for this stage.
    pub fn kind(self) -> JobKind {
        match self {
            Stage::Trim => JobKind::Trim,
            Stage::Stability => JobKind::Stability,
            Stage::Perturb { .. } => JobKind::Perturb,
            Stage::Assemble => JobKind::Assemble,
            Stage::External => JobKind::External,
            Stage::Combine => JobKind::Combine,
            Stage::Condition => JobKind::Condition,
        }
    }
}

/// How finely a design's built-in analysis is cut into jobs. Either way every
/// result is the same bit for bit; only the parallelism and the number of
/// requests differ.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum Granularity {
    /// Per condition a trim, a stability analysis, ten perturbations (these eleven
    /// parallel) and an assembly: 13 jobs of 1-40 ms, for more workers than
    /// conditions.
    Stages,
    /// Per condition one [`Stage::Condition`] job (~100 ms): 13 times fewer
    /// leases and completions, for a queue longer than the workers.
    Conditions,
}

impl Granularity {
    /// The granularity of a stored graph: [`Granularity::Conditions`] if any node
    /// is a [`Stage::Condition`].
    pub fn of_stages(stages: impl IntoIterator<Item = Stage>) -> Self {
        if stages.into_iter().any(|s| s == Stage::Condition) {
            Granularity::Conditions
        } else {
            Granularity::Stages
        }
    }
}

/// A node of the job graph: a stage and the positions (in the same graph) of the
/// nodes whose outputs are its input, in order.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
pub struct StageNode {
    /// The stage.
    pub stage: Stage,
    /// Indices into the graph of the parents, in the order their outputs are passed.
    pub parents: Vec<usize>,
    /// The flight condition (index into the study's `conditions`) whose
    /// one-condition study ([`StudySpec::at_condition`]) the job runs on; `None`
    /// for a `[flight]` study and for the `combine` node.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub condition: Option<u32>,
}

/// The job graph of one design of `spec`, parents before children. The last node's
/// output is the design's `Evaluation`.
///
/// With `[[conditions]]`: condition by condition, each condition's own graph (the
/// graph below, its nodes' `condition` set, parents shifted), then one `combine`
/// node whose parents are the conditions' last nodes in the study's order. Every
/// condition's jobs are independent of the other conditions'.
pub fn job_graph(spec: &StudySpec) -> Vec<StageNode> {
    job_graph_as(spec, Granularity::Stages)
}

/// [`job_graph`] cut at `granularity`: with [`Granularity::Conditions`] each
/// condition's graph is one [`Stage::Condition`] node (an external analysis stays
/// its one `external` node).
pub fn job_graph_as(spec: &StudySpec, granularity: Granularity) -> Vec<StageNode> {
    let condition_graph = |one: &StudySpec| match (granularity, &one.analysis) {
        (Granularity::Conditions, AnalysisChoice::Builtin) => vec![StageNode {
            stage: Stage::Condition,
            parents: vec![],
            condition: None,
        }],
        _ => condition_graph(one),
    };
    if !spec.has_conditions() {
        return condition_graph(spec);
    }
    let mut g = Vec::new();
    let mut lasts = Vec::new();
    for i in 0..spec.conditions.len() {
        let Some(one) = spec.at_condition(i) else {
            continue;
        };
        let offset = g.len();
        for node in condition_graph(&one) {
            g.push(StageNode {
                stage: node.stage,
                parents: node.parents.iter().map(|p| p + offset).collect(),
                condition: Some(i as u32),
            });
        }
        lasts.push(g.len() - 1);
    }
    g.push(StageNode {
        stage: Stage::Combine,
        parents: lasts,
        condition: None,
    });
    g
}

/// The graph of a one-condition study.
fn condition_graph(spec: &StudySpec) -> Vec<StageNode> {
    let node = |stage, parents| StageNode {
        stage,
        parents,
        condition: None,
    };
    match spec.analysis {
        AnalysisChoice::External(_) => vec![node(Stage::External, vec![])],
        _ => {
            let mut g = vec![node(Stage::Trim, vec![]), node(Stage::Stability, vec![0])];
            for index in 0..PERTURBATIONS {
                g.push(node(Stage::Perturb { index }, vec![0]));
            }
            // Trim, stability, then the perturbations in index order.
            let mut parents = vec![0, 1];
            parents.extend(2..2 + PERTURBATIONS as usize);
            g.push(node(Stage::Assemble, parents));
            g
        }
    }
}

/// The `input` of every job: the study, the design, the stage and the parents'
/// outputs in the order the graph lists them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct JobInput {
    /// The whole study (the worker needs its rotor, aircraft, numerics, constraints).
    pub study: StudySpec,
    /// The design to evaluate.
    pub design: Design,
    /// Which stage this job is.
    pub stage: Stage,
    /// Outputs of the parent jobs, in graph order.
    pub parents: Vec<serde_json::Value>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtin_graph_is_trim_then_stability_and_ten_perturbations_then_assemble() {
        let text = std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../studies/case1-soft-inplane.toml"
        ))
        .unwrap();
        let spec = StudySpec::from_toml_str(&text).unwrap();
        let g = job_graph(&spec);
        assert_eq!(g.len(), 13);
        assert_eq!(g[0].stage, Stage::Trim);
        assert!(g[0].parents.is_empty());
        assert_eq!(g[1].stage, Stage::Stability);
        assert_eq!(g[1].parents, vec![0]);
        for (i, node) in g[2..=11].iter().enumerate() {
            assert_eq!(node.stage, Stage::Perturb { index: i as u32 });
            assert_eq!(node.parents, vec![0]);
        }
        assert_eq!(g[12].stage, Stage::Assemble);
        assert_eq!(g[12].parents, (0..=11).collect::<Vec<_>>());
        assert_eq!(g[12].stage.kind(), JobKind::Assemble);
        assert_eq!(g[1].stage.kind(), JobKind::Stability);
        // Parents always come before their children.
        for (i, node) in g.iter().enumerate() {
            assert!(node.parents.iter().all(|&p| p < i));
        }
    }

    #[test]
    fn stage_serializes_with_a_tag() {
        let s = serde_json::to_string(&Stage::Perturb { index: 3 }).unwrap();
        assert_eq!(s, r#"{"stage":"perturb","index":3}"#);
        let back: Stage = serde_json::from_str(&s).unwrap();
        assert_eq!(back, Stage::Perturb { index: 3 });
        let s = serde_json::to_string(&Stage::Stability).unwrap();
        assert_eq!(s, r#"{"stage":"stability"}"#);
        assert_eq!(serde_json::from_str::<Stage>(&s).unwrap(), Stage::Stability);
    }
}
