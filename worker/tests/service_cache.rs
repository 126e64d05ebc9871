//! The worker's cache of set-ups and baseline loads (`service::StageCache`) gives
//! the same job outputs, bit for bit, as building them for every job
//! (`recipe::run_stage`): the thirteen jobs of a case-1 design other than the
//! baseline (so its trim also needs the baseline's root loads), run fresh, then
//! twice through one cache (misses, then hits), every output's JSON text equal.

use rotor_api::{Design, JobInput, PERTURBATIONS, Stage, StudySpec};
use rotor_physics::recipe::run_stage;
use rotor_worker::service::StageCache;
use rotor_worker::service::cache::CacheStats;

fn case1() -> StudySpec {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../studies/case1-soft-inplane.toml"
    );
    StudySpec::from_toml_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// The thirteen outputs of one design in graph order (trim, stability, ten
/// perturbations, assembly), each job's input built from its parents' outputs as
/// the coordinator does.
fn design_jobs(
    study: &StudySpec,
    design: &Design,
    mut run: impl FnMut(&JobInput) -> serde_json::Value,
) -> Vec<String> {
    let input = |stage, parents| JobInput {
        study: study.clone(),
        design: design.clone(),
        stage,
        parents,
    };
    let trim = run(&input(Stage::Trim, vec![]));
    let stability = run(&input(Stage::Stability, vec![trim.clone()]));
    let mut parents = vec![trim.clone(), stability];
    for index in 0..PERTURBATIONS {
        parents.push(run(&input(Stage::Perturb { index }, vec![trim.clone()])));
    }
    let assemble = run(&input(Stage::Assemble, parents.clone()));
    parents.push(assemble);
    parents.iter().map(|v| v.to_string()).collect()
}

#[test]
fn cached_jobs_equal_fresh_jobs_bit_for_bit() {
    let study = case1();
    let design: Design = serde_json::from_value(serde_json::json!({
        "study_id": "cache-test",
        "index": 2,
        "variables": {"gj": 0.9, "x_i": 0.01, "x_a": -0.02},
        "phase": "starting_set",
    }))
    .unwrap();
    let fresh = design_jobs(&study, &design, |i| run_stage(i).unwrap());
    let cache = StageCache::default();
    let cached = |i: &JobInput| rotor_physics::recipe::run_stage_with(i, &cache).unwrap();
    let first = design_jobs(&study, &design, cached);
    assert_eq!(
        cache.stats(),
        CacheStats {
            context_hits: 11,
            context_misses: 1,
            baseline_hits: 0,
            baseline_misses: 1,
        },
        "one set-up for the design's twelve physics jobs, one baseline trim"
    );
    let second = design_jobs(&study, &design, cached);
    assert_eq!(cache.stats().context_misses, 1, "second pass: hits only");
    assert_eq!(cache.stats().baseline_hits, 1);
    for (k, ((f, a), b)) in fresh.iter().zip(&first).zip(&second).enumerate() {
        assert_eq!(
            f, a,
            "job {k}: first cached pass differs from the fresh run"
        );
        assert_eq!(
            f, b,
            "job {k}: second cached pass differs from the fresh run"
        );
    }
    assert_eq!(fresh.len(), 13);
    assert!(fresh[1].contains("\"exponents\""), "stability output");
    assert!(fresh[12].contains("\"objective\""), "assemble output");
}
