//! How finely a new design's built-in analysis is cut into jobs
//! ([`rotor_api::Granularity`]): thirteen jobs per flight condition, whose eleven
//! middle ones run in parallel, or one job per condition, which costs thirteen
//! times fewer leases and completions. Both give the same results bit for bit
//! (`physics/tests/recipe_stages.rs`), so the choice is only about keeping the
//! workers busy: per-stage jobs when the workers outnumber the flight conditions
//! with work left, one job per condition when those alone can keep every slot
//! busy. (Not the ready jobs: when the coordinator is what holds the workers
//! back, the queue is empty because they wait on it, not on work.)

use rotor_api::{Granularity, JobKind, LeaseRequest, StudySpec, study::AnalysisChoice};
use std::collections::HashMap;
use std::time::{Duration, Instant};

/// The coordinator's setting (`job_granularity`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GranularityPolicy {
    /// [`Granularity::Conditions`] when the conditions with work left (of every
    /// unfinished design, [`super::live::Live::units_in_flight`]), with the new
    /// design's, fill every slot of the workers seen lately (at least one slot,
    /// when none has asked yet), or those are more than [`STAGED_SLOTS_MAX`], all
    /// of them leasing `condition` jobs; else [`Granularity::Stages`].
    #[default]
    Auto,
    /// Always thirteen jobs per condition.
    Stages,
    /// Always one job per condition (a worker that does not lease `condition`
    /// jobs gets none of these designs' jobs).
    Conditions,
}

impl std::str::FromStr for GranularityPolicy {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "auto" => Ok(Self::Auto),
            "stages" => Ok(Self::Stages),
            "conditions" => Ok(Self::Conditions),
            other => Err(format!(
                "{other:?} is not a job granularity: auto, stages or conditions"
            )),
        }
    }
}

/// The most worker slots per-stage jobs are cut for. One slot on per-stage jobs
/// asks the coordinator for about 150 jobs/s (13 jobs per ~85 ms case-1 design),
/// and one coordinator on the 2-core machine here stores 1,000-2,000 real jobs/s
/// (`rotor-bench-fleet`, docs/benchmarks.md §4): beyond about 8 slots the
/// coordinator, not the work, would keep them waiting, so larger fleets get one
/// job per condition whatever the queue.
pub const STAGED_SLOTS_MAX: u32 = 8;

/// A worker is counted for [`Fleet::slots`] this long after its last lease request.
pub const SEEN_FOR: Duration = Duration::from_secs(30);

/// The workers that asked for jobs lately, by id.
#[derive(Debug, Default)]
pub struct Fleet {
    seen: HashMap<String, Seen>,
}

#[derive(Debug, Clone, Copy)]
struct Seen {
    at: Instant,
    /// Jobs it runs at once (`LeaseRequest::slots`, else its `max_jobs`).
    slots: u32,
    /// Whether it leases `condition` jobs (named in its `kinds`).
    conditions: bool,
}

impl Fleet {
    /// Records a lease request.
    /// (Every lease request comes here: a known worker's entry is updated in
    /// place, without a copy of its id.)
    pub fn saw(&mut self, req: &LeaseRequest, now: Instant) {
        let seen = Seen {
            at: now,
            slots: req.slots.or(req.max_jobs).unwrap_or(1).max(1),
            conditions: req.kinds.contains(&JobKind::Condition),
        };
        match self.seen.get_mut(&req.worker_id.0) {
            Some(s) => *s = seen,
            None => {
                self.seen.insert(req.worker_id.0.clone(), seen);
            }
        }
    }

    /// The slots of the workers seen within [`SEEN_FOR`] of `now`, if every one
    /// of them leases `condition` jobs (`None` if one does not; 0 if none was seen,
    /// e.g. a study submitted before its workers start).
    pub fn slots(&mut self, now: Instant) -> Option<u32> {
        self.seen
            .retain(|_, s| now.saturating_duration_since(s.at) < SEEN_FOR);
        if self.seen.values().any(|s| !s.conditions) {
            return None;
        }
        Some(self.seen.values().map(|s| s.slots).sum())
    }
}

/// The granularity of a new design of `spec` under `policy`, with `in_flight`
/// conditions of unfinished designs that have work left and `slots` from
/// [`Fleet::slots`].
pub fn choose(
    policy: GranularityPolicy,
    spec: &StudySpec,
    in_flight: usize,
    slots: Option<u32>,
) -> Granularity {
    if !matches!(spec.analysis, AnalysisChoice::Builtin) {
        return Granularity::Stages;
    }
    match policy {
        GranularityPolicy::Stages => Granularity::Stages,
        GranularityPolicy::Conditions => Granularity::Conditions,
        GranularityPolicy::Auto => {
            let units = spec.conditions.len().max(1);
            // No worker seen yet counts as one slot: until one asks, nothing says
            // the design's stages would find more workers to share them.
            match slots {
                Some(n) if n > STAGED_SLOTS_MAX || in_flight + units >= n.max(1) as usize => {
                    Granularity::Conditions
                }
                _ => Granularity::Stages,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn req(id: &str, slots: Option<u32>, conditions: bool) -> LeaseRequest {
        LeaseRequest {
            worker_id: id.into(),
            kinds: if conditions {
                vec![JobKind::Trim, JobKind::Condition]
            } else {
                vec![JobKind::Trim]
            },
            max_jobs: Some(3),
            analysis: None,
            slots,
        }
    }

    fn study(file: &str) -> StudySpec {
        let path = format!("{}/../studies/{file}", env!("CARGO_MANIFEST_DIR"));
        StudySpec::from_toml_str(&std::fs::read_to_string(path).unwrap()).unwrap()
    }

    #[test]
    fn slots_add_up_over_the_workers_seen_lately_that_lease_condition_jobs() {
        let t0 = Instant::now();
        let mut f = Fleet::default();
        assert_eq!(f.slots(t0), Some(0), "no worker seen");
        f.saw(&req("a", Some(1), true), t0);
        f.saw(&req("b", None, true), t0);
        // b says no slots: its max_jobs (3) counts.
        assert_eq!(f.slots(t0), Some(4));
        // The same worker again replaces its entry.
        f.saw(&req("a", Some(2), true), t0);
        assert_eq!(f.slots(t0), Some(5));
        f.saw(&req("old", Some(1), false), t0);
        assert_eq!(f.slots(t0), None, "a worker that cannot run them");
        // Long gone workers do not count.
        let later = t0 + SEEN_FOR + Duration::from_secs(1);
        f.saw(&req("c", Some(8), true), later);
        assert_eq!(f.slots(later), Some(8));
    }

    #[test]
    fn auto_cuts_per_condition_only_when_the_conditions_in_flight_fill_the_slots() {
        let case1 = study("case1-soft-inplane.toml");
        let case4 = study("case4-speed-range.toml");
        let auto = GranularityPolicy::Auto;
        // One worker: nothing to run beside a case-1 design.
        assert_eq!(choose(auto, &case1, 0, Some(1)), Granularity::Conditions);
        // Two: a lone case-1 design is better cut in stages...
        assert_eq!(choose(auto, &case1, 0, Some(2)), Granularity::Stages);
        // ... unless another design is unfinished.
        assert_eq!(choose(auto, &case1, 1, Some(2)), Granularity::Conditions);
        // Case 4's four conditions fill four slots, not five.
        assert_eq!(choose(auto, &case4, 0, Some(4)), Granularity::Conditions);
        assert_eq!(choose(auto, &case4, 0, Some(5)), Granularity::Stages);
        // More slots than one coordinator can feed with per-stage jobs.
        let many = STAGED_SLOTS_MAX + 1;
        assert_eq!(
            choose(auto, &case1, 0, Some(STAGED_SLOTS_MAX)),
            Granularity::Stages
        );
        assert_eq!(choose(auto, &case1, 0, Some(many)), Granularity::Conditions);
        // A worker that cannot run `condition` jobs: stages, which every worker can.
        assert_eq!(choose(auto, &case4, 100, None), Granularity::Stages);
        // No worker seen yet: as one slot.
        assert_eq!(choose(auto, &case1, 0, Some(0)), Granularity::Conditions);
        let fixed = GranularityPolicy::Stages;
        assert_eq!(choose(fixed, &case4, 100, Some(1)), Granularity::Stages);
        let fixed = GranularityPolicy::Conditions;
        assert_eq!(choose(fixed, &case1, 0, None), Granularity::Conditions);
        assert_eq!("auto".parse(), Ok(GranularityPolicy::Auto));
        assert!(
            "coarse"
                .parse::<GranularityPolicy>()
                .unwrap_err()
                .contains("stages")
        );
    }
}
